// Tests of apps/animate.cpp (the HTML animation) and of the CSV columns it reads, which
// verification/simulation/simulation.cpp writes: every body's pose and what the law saw.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <walker/apps/animate.hpp>
#include <walker/apps/csv.hpp>
#include <walker/core/constants.hpp>
#include <walker/model/urdf_import.hpp>
#include <walker/verification/simulation/simulation.hpp>

#include "support/minipup.hpp"

using namespace walker;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh directory under the temp dir, named by the process too: other worktrees may run
/// the same test at the same time.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("walker_test_animate_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A short run of `preset` under law pd written as simulate does: run.csv and
/// run.morphology.json.  `lift` > 0 starts it in the air.
fs::path writeRun(const fs::path& dir, const model::Morphology& morph, double lift = 0,
                  host::Mode mode = host::Mode::continuous) {
  host::HostOptions ho;
  ho.law.id = control::LawId::pd;
  ho.law.gains = control::Gains::defaults(morph.jointCount());
  ho.mode = mode;
  ho.rate_hz = 1000;
  sim::SimOptions so;
  so.duration = 0.1;
  so.integrator = mode == host::Mode::sampled ? sim::IntegratorKind::rk_merson
                                              : sim::IntegratorKind::cpodes;
  sim::Simulation simulation(morph, ho, so);
  if (lift > 0)
    simulation.model().setPose(simulation.initialState(), morph.posture, 0, 0, 0, lift);
  const fs::path csv = dir / "run.csv";
  std::ofstream out(csv);
  sim::CsvWriter w(out, simulation.model(), simulation.host().options().law.id);
  simulation.run([&](const sim::Sample& s) { w.write(s); });
  out.close();
  std::ofstream(apps::morphologyPathFor(csv.string())) << model::toJson(morph);
  return csv;
}

fs::path writeRun(const fs::path& dir, const std::string& preset, double lift = 0,
                  host::Mode mode = host::Mode::continuous) {
  return writeRun(dir, model::preset(preset), lift, mode);
}

/// The RUN object inlined into a page.
nlohmann::json runOf(const std::string& page) {
  const std::string key = "var RUN = ";
  const auto a = page.find(key);
  BOOST_REQUIRE(a != std::string::npos);
  const auto b = page.find(";\n</script>", a);
  BOOST_REQUIRE(b != std::string::npos);
  return nlohmann::json::parse(page.substr(a + key.size(), b - a - key.size()));
}

}  // namespace

BOOST_AUTO_TEST_CASE(side_file_path) {
  BOOST_TEST(apps::morphologyPathFor("out/run.csv") == "out/run.morphology.json");
  BOOST_TEST(apps::morphologyPathFor("run") == "run.morphology.json");
}

// The poses are those of the bodies: the base's is the trunk's, every foot sphere of a
// standing walker touches the ground, and the quaternions are unit.
BOOST_AUTO_TEST_CASE(pose_columns_place_the_bodies) {
  const fs::path dir = scratch("poses");
  const fs::path csv = writeRun(dir, "arachnid");
  const apps::Table t = apps::readCsv(csv.string());
  const model::Morphology m = model::preset("arachnid");
  const auto bodies = sim::bodyNames(m);
  BOOST_TEST(bodies.size() == static_cast<size_t>(m.jointCount() + 1));
  for (size_t r = 0; r < t.rows(); ++r) {
    for (const char* a : {"x", "y", "z"})
      BOOST_TEST(t.col(std::string("pose_trunk_middle_") + a)[r] ==
                     t.col(std::string("trunk_") + a)[r],
                 boost::test_tools::tolerance(1e-9));
    for (const std::string& b : bodies) {
      double n2 = 0;
      for (const char* a : {"qw", "qx", "qy", "qz"}) n2 += std::pow(t.col("pose_" + b + "_" + a)[r], 2);
      BOOST_TEST(std::abs(n2 - 1) < 1e-6);
    }
    for (const model::Leg& leg : m.walker().legs) {
      // Foot centre = tibia origin + R (length, 0, 0); R from the quaternion.
      const std::string p = "pose_" + leg.name + "_tibia_";
      const double w = t.col(p + "qw")[r], x = t.col(p + "qx")[r], y = t.col(p + "qy")[r],
                   z = t.col(p + "qz")[r];
      const double L = leg.links[2].length;
      const double foot_z = t.col(p + "z")[r] + L * 2 * (x * z - w * y);
      const double bottom = foot_z - m.walker().foot_radius - m.ground.height;
      BOOST_TEST(std::abs(bottom) < 1e-3, leg.name << " foot bottom at " << bottom << " m");
    }
  }
}

// In continuous mode the law sees the exact measurement; with --gaf pads in sampled mode
// the pad readings are multiples of 0.7 kgf (checked in test_sensors); here: the columns
// exist and equal the exact ones in continuous mode.
BOOST_AUTO_TEST_CASE(seen_columns) {
  const fs::path dir = scratch("seen");
  const apps::Table t = apps::readCsv(writeRun(dir, "mammal").string());
  for (size_t r = 0; r < t.rows(); ++r) {
    for (const char* a : {"x", "y", "z"})
      BOOST_TEST(t.col(std::string("seen_com_v") + a)[r] == t.col(std::string("com_v") + a)[r]);
    for (const char* leg : {"RR", "FR", "FL", "RL"})
      BOOST_TEST(t.col(std::string("seen_F_") + leg + "_z")[r] ==
                 t.col(std::string("F_") + leg + "_z")[r]);
  }
  // Sampled mode: what the law saw at the last sample.  Every output row that is a control
  // sample is recorded just after that sample is taken, so in the ideal tier (no sensor
  // models) it saw the exact value of that instant.
  const fs::path d2 = scratch("seen_sampled");
  const apps::Table s = apps::readCsv(writeRun(d2, "mammal", 0.01, host::Mode::sampled).string());
  double differ = 0;
  for (size_t r = 0; r < s.rows(); ++r)
    differ = std::max(differ, std::abs(s.col("seen_com_vz")[r] - s.col("com_vz")[r]));
  BOOST_TEST(differ == 0);
}

// The CSV carries the recorded values exactly: read back (strtod, as walker plot and
// animate read it), every number of every row is the Sample's double bit for bit, and the
// header has one column per field.  A sampled run of (36) with a budget that binds, so that
// few columns are all zeros and its outputs (kappa, f_v, p_s) are columns.
BOOST_AUTO_TEST_CASE(csv_round_trips_the_samples_bit_for_bit) {
  const fs::path dir = scratch("round_trip");
  const model::Morphology morph = model::preset("arachnid");
  host::HostOptions ho;
  ho.law.id = control::LawId::eq36;
  ho.law.gains = control::Gains::defaults(morph.jointCount());
  ho.law.pss.budget = 0.05;
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 1000;
  sim::SimOptions so;
  so.duration = 0.1;
  so.integrator = sim::IntegratorKind::rk_merson;
  sim::Simulation simulation(morph, ho, so);
  simulation.model().setPose(simulation.initialState(), morph.posture, 0, 0, 0, 0.002);
  const fs::path csv = dir / "run.csv";
  std::vector<sim::Sample> samples;
  {
    std::ofstream out(csv);
    sim::CsvWriter w(out, simulation.model(), simulation.host().options().law.id);
    simulation.run([&](const sim::Sample& s) { w.write(s), samples.push_back(s); });
  }
  const apps::Table t = apps::readCsv(csv.string());
  BOOST_REQUIRE_EQUAL(t.rows(), samples.size());
  const int n = morph.jointCount(), feet = static_cast<int>(morph.walker().legs.size());
  BOOST_TEST(t.names.size() == static_cast<size_t>(1 + 6 * n + 3 * feet + 18 + 7 +
                                                   (host::kLedgerSize - 2) + 3 + 5 + 3 + feet +
                                                   7 * (n + 1)));
  const auto& joints = simulation.model().joints();
  const auto bodies = sim::bodyNames(morph);
  size_t checked = 0, nonzero = 0;
  auto same = [&](const std::string& column, size_t r, double x) {
    const double y = t.col(column)[r];
    BOOST_TEST(std::memcmp(&x, &y, sizeof x) == 0, column << " row " << r << std::setprecision(17)
                                                           << ": wrote " << x << ", read " << y);
    ++checked, nonzero += x != 0;
  };
  for (size_t r = 0; r < samples.size(); ++r) {
    const sim::Sample& s = samples[r];
    same("t", r, s.t);
    for (int k = 0; k < n; ++k) {
      const std::string& j = joints[k].name;
      same("q_" + j, r, s.q[k]), same("qd_" + j, r, s.qdot[k]), same("tau_" + j, r, s.tau[k]);
      same("qdes_" + j, r, s.q_des[k]), same("qddes_" + j, r, s.qdot_des[k]);
      same("taupss_" + j, r, s.tau_pss[k]);
    }
    for (int f = 0; f < feet; ++f) {
      const std::string leg = morph.walker().legs[f].name;
      for (int a = 0; a < 3; ++a)
        same("F_" + leg + "_" + "xyz"[a], r, s.foot_force[3 * f + a]);
      same("seen_F_" + leg + "_z", r, s.seen_foot_fz[f]);
    }
    for (int a = 0; a < 3; ++a) {
      const std::string x(1, "xyz"[a]);
      same("com_" + x, r, s.com[a]), same("com_v" + x, r, s.com_vel[a]);
      same("trunk_" + x, r, s.trunk_pos[a]), same("trunk_v" + x, r, s.trunk_vel[a]);
      same("trunk_w" + x, r, s.trunk_omega[a]), same("seen_com_v" + x, r, s.seen_com_vel[a]);
      same(std::string("trunk_") + (a == 0 ? "roll" : a == 1 ? "pitch" : "yaw"), r, s.trunk_rpy[a]);
    }
    same("kinetic_energy", r, s.kinetic_energy), same("potential_gravity", r, s.potential_gravity);
    same("potential_contact", r, s.potential_contact);
    same("dissipated_contact", r, s.dissipated_contact);
    same("actuator_work", r, s.ledger.W_act), same("contact_work", r, s.ledger.W_c);
    same("energy_residual", r, s.physicsEnergy() - samples[0].physicsEnergy());
    for (size_t i = 2; i < host::kLedgerSize; ++i)
      same(host::kLedgerTerms[i].name, r, s.ledger.*host::kLedgerTerms[i].member);
    // (36)'s outputs, in its order: κ and p_s are the Sample's own fields too.
    BOOST_REQUIRE_EQUAL(s.law_outputs.size(), 3u);
    same("kappa", r, s.kappa), same("f_v", r, s.law_outputs[1]), same("p_s", r, s.p_s);
    BOOST_TEST(s.law_outputs[0] == s.kappa);
    BOOST_TEST(s.law_outputs[2] == s.p_s);
    same("sigma", r, s.sigma), same("pss_power", r, s.pss_power);
    same("pss_active", r, s.pss_active ? 1 : 0);
    same("spring_energy", r, s.spring_energy), same("feet_in_contact", r, s.feet_in_contact);
    for (size_t b = 0; b < bodies.size(); ++b)
      for (int a = 0; a < 7; ++a)
        same("pose_" + bodies[b] + "_" + std::vector<std::string>{"x", "y", "z", "qw", "qx", "qy", "qz"}[a],
             r, s.body_pose[7 * b + a]);
  }
  BOOST_TEST(checked == t.names.size() * t.rows());  // every column, every row
  BOOST_TEST(nonzero > checked / 2);
}

BOOST_AUTO_TEST_CASE(page_is_self_contained_and_carries_the_run) {
  const fs::path dir = scratch("page");
  const fs::path csv = writeRun(dir, "arachnid", 0.02);
  std::ostringstream log;
  BOOST_TEST(apps::animateRun(csv.string(), (dir / "run.html").string(), log) == 0, log.str());
  const std::string page = slurp(dir / "run.html");
  // three.js and OrbitControls inlined; nothing fetched.
  BOOST_TEST(page.find("REVISION=\"111\"") != std::string::npos);
  BOOST_TEST(page.find("THREE.OrbitControls") != std::string::npos);
  BOOST_TEST(page.find("<script src") == std::string::npos);
  BOOST_TEST(page.find("<link") == std::string::npos);
  BOOST_TEST(page.find("@RUN_JSON@") == std::string::npos);
  const nlohmann::json run = runOf(page);
  const apps::Table t = apps::readCsv(csv.string());
  const model::Morphology m = model::preset("arachnid");
  BOOST_TEST(run["t"].size() == t.rows());
  BOOST_TEST(run["bodies"].size() == static_cast<size_t>(m.jointCount() + 1));
  BOOST_TEST(run["feet"].size() == m.walker().legs.size());
  for (const auto& p : run["pose"]) BOOST_TEST(p.size() == 7 * t.rows());
  for (const auto& f : run["force"]) BOOST_TEST(f.size() == 3 * t.rows());
  BOOST_TEST(run["trunk"].size() == 3 * t.rows());
  // Shapes from the morphology: the middle segment's box, the RR tibia's cylinder.
  BOOST_TEST(run["bodies"][0]["shape"] == "box");
  BOOST_TEST(run["bodies"][0]["size"][0].get<double>() == m.walker().segments[1].size[0]);
  BOOST_TEST(run["bodies"][3]["name"] == "RR_tibia");
  BOOST_TEST(run["bodies"][3]["length"].get<double>() == m.walker().legs[0].links[2].length);
  BOOST_TEST(run["feet"][0]["body"] == 3);
  // The data are the CSV's, rounded to 6 significant digits.
  const double z = t.col("pose_RR_tibia_z")[5];
  BOOST_TEST(run["pose"][3][7 * 5 + 2].get<double>() == z, boost::test_tools::tolerance(1e-5));
}

// Bad input: a clear message naming what is missing, exit status 2, no page.
BOOST_AUTO_TEST_CASE(refuses_bad_input) {
  const fs::path dir = scratch("bad");
  const fs::path csv = writeRun(dir, "arachnid");
  std::ostringstream log;
  // No side file and no --morphology.
  fs::remove(apps::morphologyPathFor(csv.string()));
  BOOST_TEST(apps::animateRun(csv.string(), (dir / "a.html").string(), log) == 2);
  BOOST_TEST(log.str().find("run.morphology.json not found") != std::string::npos, log.str());
  BOOST_TEST(!fs::exists(dir / "a.html"));
  // The wrong robot: a six-legged morphology's bodies are not in the CSV.
  log.str("");
  const std::string six = (dir / "six.json").string();
  std::ofstream(six) << model::toJson(model::withLegCount(model::preset("arachnid"), 6));
  apps::AnimateOptions o;
  o.morphology = six;
  BOOST_TEST(apps::animateRun(csv.string(), (dir / "b.html").string(), log, o) == 2);
  BOOST_TEST(log.str().find("missing columns pose_MR_coxa_x") != std::string::npos, log.str());
  // With the right preset named, it works without the side file.
  log.str("");
  o.morphology = "arachnid";
  BOOST_TEST(apps::animateRun(csv.string(), (dir / "c.html").string(), log, o) == 0, log.str());
  // A CSV without pose columns (written before they existed).
  log.str("");
  const fs::path old = dir / "old.csv";
  std::ofstream(old) << "t,trunk_x,trunk_y,trunk_z\n0,0,0,0.1\n";
  BOOST_TEST(apps::animateRun(old.string(), (dir / "d.html").string(), log, o) == 2);
  BOOST_TEST(log.str().find("pose_trunk_middle_x") != std::string::npos, log.str());
  // A NUL byte inside a value: "1\0 2" is not the number 1.
  {
    const fs::path nul = dir / "nul.csv";
    std::ofstream(nul) << "t,trunk_z\n0,0.1\n" << std::string("1\0 2", 4) << ",0.1\n";
    const std::string msg = [&] {
      try {
        apps::readCsv(nul.string());
      } catch (const apps::CsvError& e) {
        return std::string(e.what());
      }
      return std::string("no error");
    }();
    BOOST_TEST(msg.find("line 3, column t") != std::string::npos, msg);
    BOOST_TEST(msg.find("is not a number") != std::string::npos, msg);
  }
  // An unwritable output.
  log.str("");
  BOOST_TEST(apps::animateRun(csv.string(), (dir / "no/such/dir/e.html").string(), log, o) == 2);
  BOOST_TEST(log.str().find("cannot write") != std::string::npos, log.str());
}

// An imported robot is drawn: a body without shapes as the box of its inertia (the box's own
// inertia, turned back by its quaternion, is the body's), a body with shapes (the URDF's
// primitives) as those, rods from the base to each hip joint and from each foot's body to
// its sphere, the feet and their force columns by foot name.
BOOST_AUTO_TEST_CASE(an_imported_robot_is_drawn_from_its_inertia_and_skeleton) {
  model::Morphology pup = test::minipup();
  const fs::path dir = scratch("robot");
  const fs::path csv = writeRun(dir, pup);
  // The drawing only: the base's inertia replaced by a 0.3 x 0.2 x 0.1 m box's of 2 kg,
  // turned by 30 degrees about z (so the principal axes are not the body's).
  const double m = 2, a = 0.3, b = 0.2, c = 0.1, th = kPi / 6;
  Eigen::Matrix3d Ibox = Eigen::Vector3d(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c),
                                         m / 12 * (a * a + b * b)).asDiagonal();
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d I = Rz * Ibox * Rz.transpose();
  model::RobotBody& base = pup.robot().bodies[0];
  base.shapes.clear();  // drawn from its inertia
  // A body with shapes: a cylinder turned 90 degrees about x, off its frame's origin.
  model::RobotBody& thigh = pup.robot().bodies.at(pup.robot().bodyIndex("FL_thigh"));
  model::BodyShape cyl;
  cyl.kind = model::ShapeKind::cylinder;
  cyl.radius = 0.012;
  cyl.length = 0.08;
  cyl.origin = {{0, 0, -0.04}, {kPi / 2, 0, 0}};
  thigh.shapes = {cyl};
  base.inertial.mass = m;
  base.inertial.inertia = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
  std::ofstream(apps::morphologyPathFor(csv.string()), std::ios::trunc) << model::toJson(pup);
  std::ostringstream log;
  const fs::path html = dir / "run.html";
  BOOST_TEST_REQUIRE(apps::animateRun(csv.string(), html.string(), log) == 0, log.str());
  const nlohmann::json run = runOf(slurp(html));

  BOOST_TEST_REQUIRE(run["bodies"].size() == pup.robot().bodies.size());
  const nlohmann::json& parts = run["bodies"][0]["parts"];
  BOOST_TEST_REQUIRE(parts.size() == 5u, parts.dump());  // its box and 4 rods to the hips
  const nlohmann::json& box = parts[0];
  BOOST_TEST(box["kind"] == "box");
  const Eigen::Vector3d size(box["size"][0], box["size"][1], box["size"][2]);
  const Eigen::Quaterniond q(box["quat"][0], box["quat"][1], box["quat"][2], box["quat"][3]);
  Eigen::Matrix3d Iown = Eigen::Vector3d(m / 12 * (size[1] * size[1] + size[2] * size[2]),
                                         m / 12 * (size[0] * size[0] + size[2] * size[2]),
                                         m / 12 * (size[0] * size[0] + size[1] * size[1]))
                             .asDiagonal();
  const Eigen::Matrix3d back = q.toRotationMatrix() * Iown * q.toRotationMatrix().transpose();
  BOOST_TEST((back - I).norm() < 1e-5 * I.norm(), "box " << size.transpose() << " gives\n"
                                                           << back << "\nnot\n" << I);
  std::vector<double> sides{size[0], size[1], size[2]};
  std::sort(sides.begin(), sides.end());
  BOOST_TEST(std::fabs(sides[0] - c) < 2e-4);
  BOOST_TEST(std::fabs(sides[2] - a) < 2e-4);
  for (std::size_t k = 1; k < parts.size(); ++k) BOOST_TEST(parts[k]["kind"] == "rod");
  // The thigh: its cylinder, no inertia box, then its rods.
  const nlohmann::json& tparts = run["bodies"][pup.robot().bodyIndex("FL_thigh")]["parts"];
  BOOST_TEST_REQUIRE(tparts.size() >= 2u, tparts.dump());
  BOOST_TEST(tparts[0]["kind"] == "cylinder");
  BOOST_TEST(tparts[0]["radius"].get<double>() == 0.012);
  BOOST_TEST(tparts[0]["length"].get<double>() == 0.08);
  BOOST_TEST(tparts[0]["pos"][2].get<double>() == -0.04);
  BOOST_TEST(tparts[0]["quat"][0].get<double>() == std::cos(kPi / 4), boost::test_tools::tolerance(1e-7));
  BOOST_TEST(tparts[0]["quat"][1].get<double>() == std::sin(kPi / 4), boost::test_tools::tolerance(1e-7));
  for (std::size_t k = 1; k < tparts.size(); ++k) BOOST_TEST(tparts[k]["kind"] == "rod");

  BOOST_TEST_REQUIRE(run["feet"].size() == 4u);
  for (std::size_t f = 0; f < 4; ++f) {
    const nlohmann::json& foot = run["feet"][f];
    BOOST_TEST(foot["leg"] == pup.robot().feet[f].name);
    BOOST_TEST(foot["radius"].get<double>() == pup.robot().feet[f].radius);
    const int body = foot["body"];
    BOOST_TEST_REQUIRE(body > 0);
    BOOST_TEST(run["bodies"][body]["name"] == pup.robot().bodies[pup.robot().feet[f].body].name);
    // The foot body's rods end at its sphere's centre.
    bool reaches = false;
    for (const auto& p : run["bodies"][body]["parts"])
      if (p["kind"] == "rod" && p["to"] == foot["centre"]) reaches = true;
    BOOST_TEST(reaches, "no rod of " << run["bodies"][body]["name"] << " reaches its foot");
  }
}
