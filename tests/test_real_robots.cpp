// Real robots in the tests (issue 19 item 7): three quadrupeds' URDFs as their makers
// publish them (tests/data/<robot>/: Unitree's A1 and Go1, ANYbotics' ANYmal B; meshes
// removed, licences and a README beside them) run through the commands as a user would:
// `walker model import-urdf` in a standing posture, `walker simulate --law pd` for 3 s,
// `walker animate` of the run.  Each must import with every foot on the ground, stand
// with the trunk sagging less than 5 % of its leg length and the plausibility check
// passing, and animate.
//
// The gains (tests/data/<robot>/controller.json): the default K_P = 2 N m/rad is the
// 1.2 kg walker's.  A robot of mass m on n feet with legs of length l loads each leg's
// joints with torques of about m g l / n (the foot's share of the weight times a lever
// of the order of l), so a joint sags by an angle of about m g l / (n K_P).  For a sag
// angle of 0.05 rad (a sag of the trunk of a few per cent of l at most):
//   K_P = 20 m g l / n,
// rounded; K_D = 0.4 sqrt(K_P I) with I = (m / n) l², the leg's share of the body seen
// from a hip, a damping ratio of about 0.2.  With the numbers:
//   A1:       m = 13.74 kg, l = 0.4 m (thigh 0.2 + calf 0.2):           K_P = 270, K_D = 5;
//   Go1:      m = 13.10 kg, l = 0.426 m (thigh 0.213 + calf 0.213):     K_P = 275, K_D = 5;
//   ANYmal B: m = 30.42 kg, l = 0.564 m (thigh 0.25 + knee to foot 0.314): K_P = 840, K_D = 18.
// The import's posture puts each foot under its hip (checked) with the knee bent moderately.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <walker/verification/simulation/csv_schema.hpp>

#include "support/run_walker.hpp"

namespace fs = std::filesystem;
namespace csv = walker::sim::csv;

namespace {

const fs::path kDir =
    fs::temp_directory_path() / ("walker_test_real_robots_" + std::to_string(::getpid()));
const fs::path kData = fs::path(WALKER_SOURCE_DIR) / "tests" / "data";

struct Robot {
  std::string name;     ///< tests/data/<name>/<name>.urdf
  std::string feet;     ///< --feet
  std::string posture;  ///< --posture
  double leg_length;    ///< hip pitch to knee to foot centre [m]
  std::string
      hip;  ///< the body on each leg's hip pitch joint: "{leg}" is the foot's first 2 letters
};

/// LF=0.6 style lists: every leg's hip pitch and knee.
std::string posture(const std::vector<std::string>& legs, const std::string& hip, double hip_value,
                    const std::string& knee, double knee_value) {
  std::string s;
  for (const std::string& leg : legs)
    s += (s.empty() ? "" : ",") + leg + hip + "=" + std::to_string(hip_value) + "," + leg + knee +
         "=" + std::to_string(knee_value);
  return s;
}

/// ANYmal's hind legs bend the other way ("xx": knees inwards): the front legs' angles negated.
std::string anymalPosture() {
  return posture({"LF", "RF"}, "_HFE", 0.6, "_KFE", -0.73) + "," +
         posture({"LH", "RH"}, "_HFE", -0.6, "_KFE", 0.73);
}

const std::vector<Robot> kRobots{
    // Equal thigh and calf: calf = -2 thigh puts the foot under the hip.
    {"a1", "FL_foot,FR_foot,RR_foot,RL_foot",
     posture({"FR", "FL", "RR", "RL"}, "_thigh_joint", 0.75, "_calf_joint", -1.5), 0.4,
     "{leg}_thigh"},
    {"go1", "FL_foot,FR_foot,RR_foot,RL_foot",
     posture({"FR", "FL", "RR", "RL"}, "_thigh_joint", 0.75, "_calf_joint", -1.5), 0.426,
     "{leg}_thigh"},
    // The foot centre is (0.1, 0, -0.298) m from the knee on the front shanks (-0.1 on the
    // hind ones): 0.314 m at 0.32 rad forward of the shank's axis, so HFE 0.6 with KFE -0.73
    // puts it under the hip: 0.25 sin 0.6 = 0.141 m back to the knee, 0.314 cos(1.247 + 0.6
    // - 0.73) = 0.138 m forward to the foot.
    {"anymal_b", "LF_FOOT,RF_FOOT,LH_FOOT,RH_FOOT", anymalPosture(), 0.564, "{leg}_THIGH"},
};

struct Fixture {
  Fixture() { fs::create_directories(kDir); }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(kDir, ec);
  }
};

/// The number after `label` in `text` (the first one); the test fails if there is none.
double numberAfter(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  BOOST_TEST_REQUIRE(at != std::string::npos, "no \"" << label << "\" in:\n" << text);
  return std::stod(text.substr(at + label.size()));
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

/// The feet in the standing posture (the CSV's first row: the bodies' poses) lie under the
/// hip pitch axes: each foot centre (its body's pose applied to the centre `morphology
/// show` prints) within 2 % of the leg length of its hip body's origin, fore and aft.
void feetUnderHips(const Robot& r, const fs::path& dir, const fs::path& model) {
  const auto shown = walker::test::runWalkerIn(dir, {"morphology", "show", model.string()}, 30);
  BOOST_TEST_REQUIRE(shown.status == 0, shown.output);
  std::ifstream in(dir / "run.csv");
  std::string header, row;
  BOOST_TEST_REQUIRE(static_cast<bool>(std::getline(in, header)));
  BOOST_TEST_REQUIRE(static_cast<bool>(std::getline(in, row)));
  const std::vector<std::string> names = split(header, ','), values = split(row, ',');
  BOOST_TEST_REQUIRE(names.size() == values.size());
  auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    BOOST_TEST_REQUIRE((it != names.end()), "no column " << name);
    return std::stod(values[it - names.begin()]);
  };
  for (const std::string& foot : split(r.feet, ',')) {
    BOOST_TEST_CONTEXT(r.name << " " << foot) {
      std::smatch m;
      const std::regex line("\\n    " + foot +
                            "  radius \\S+ m on (\\S+) at \\(([^,]+), ([^,]+), ([^)]+)\\) m\\n");
      BOOST_TEST_REQUIRE(std::regex_search(shown.output, m, line), shown.output);
      const std::string body = m[1];
      const double c[3] = {std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
      const double w = column(csv::pose_qw.name(body)), x = column(csv::pose_qx.name(body)),
                   y = column(csv::pose_qy.name(body)), z = column(csv::pose_qz.name(body));
      // The x row of the body's rotation matrix, from its unit quaternion.
      const double foot_x = column(csv::pose_x.name(body)) + (1 - 2 * (y * y + z * z)) * c[0] +
                            2 * (x * y - w * z) * c[1] + 2 * (x * z + w * y) * c[2];
      std::string hip = r.hip;
      hip.replace(hip.find("{leg}"), 5, foot.substr(0, 2));
      const double hip_x = column(csv::pose_x.name(hip));
      BOOST_TEST(std::abs(foot_x - hip_x) < 0.02 * r.leg_length,
                 foot << " at x = " << foot_x << " m, its hip " << hip << " at " << hip_x << " m");
    }
  }
}

/// `fitted`: with the default gains a general robot gets (fitted to its weight and legs,
/// docs/theory.md section 4.4) instead of its controller file.
void importSimulateAnimate(const Robot& r, bool fitted = false) {
  const fs::path dir = kDir / (r.name + (fitted ? "_fitted" : ""));
  fs::create_directories(dir);
  const fs::path data = kData / r.name;
  const fs::path model = dir / (r.name + ".json");

  const auto imported =
      walker::test::runWalkerIn(dir,
                                {"model", "import-urdf", (data / (r.name + ".urdf")).string(),
                                 "--feet", r.feet, "--posture", r.posture, "--out", model.string()},
                                30);
  BOOST_TEST_REQUIRE(imported.status == 0, imported.output);
  BOOST_TEST(
      imported.output.find("4 of 4 feet within 1 mm of the ground in the standing posture") !=
          std::string::npos,
      imported.output);

  std::vector<std::string> args{"simulate", "--morphology", model.string(), "--law", "pd",
                                "--duration", "3", "--out", "run.csv"};
  if (!fitted) args.insert(args.end(), {"--controller", (data / "controller.json").string()});
  const auto run = walker::test::runWalkerIn(dir, args, 60);
  BOOST_TEST(run.output.find(fitted ? "(the robot's, from its weight and legs)" : "gains: K_P") !=
                 std::string::npos,
             run.output);
  BOOST_TEST_REQUIRE(run.status == 0, run.output);
  BOOST_TEST(run.output.find("STOPPED") == std::string::npos, run.output);
  BOOST_TEST(run.output.find("  plausible (") != std::string::npos, run.output);
  BOOST_TEST(std::regex_search(run.output, std::regex("\\n  plausible \\([^\\n]*\\): yes\\n")),
             run.output);
  BOOST_TEST(run.output.find("feet in contact 4/4") != std::string::npos, run.output);
  const double z_start = numberAfter(run.output, "trunk height: start ");
  const double z_end = numberAfter(run.output, " m, end ");
  const double sag = z_start - z_end;
  BOOST_TEST_MESSAGE(r.name << ": trunk height " << z_start << " -> " << z_end << " m, sag "
                            << sag * 1000 << " mm = " << 100 * sag / r.leg_length
                            << " % of the leg");
  BOOST_TEST(z_start > 0.5 * r.leg_length,
             "standing at " << z_start << " m on legs of " << r.leg_length << " m");
  BOOST_TEST(sag < 0.05 * r.leg_length, r.name << " sagged " << sag << " m:\n" << run.output);
  BOOST_TEST(sag > -0.01 * r.leg_length, r.name << " rose " << -sag << " m:\n" << run.output);
  // Level at the end: the weight shared by both ends, not tipping on one pair of legs.
  const std::size_t at = run.output.find("trunk roll/pitch at end: ");
  BOOST_TEST_REQUIRE(at != std::string::npos, run.output);
  std::istringstream rp(run.output.substr(at + 25));
  double roll = 0, pitch = 0;
  std::string slash;
  rp >> roll >> slash >> pitch;
  BOOST_TEST(std::abs(roll) < 2.0, run.output);
  BOOST_TEST(std::abs(pitch) < 2.0, run.output);
  feetUnderHips(r, dir, model);

  const auto anim = walker::test::runWalkerIn(dir, {"animate", "run.csv", "--out", "run.html"}, 60);
  BOOST_TEST_REQUIRE(anim.status == 0, anim.output);
  BOOST_TEST_REQUIRE(fs::exists(dir / "run.html"));
  std::ifstream html(dir / "run.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  BOOST_TEST(page.size() > 100000u);
  const std::string foot = r.feet.substr(0, r.feet.find(','));
  BOOST_TEST(page.find(foot) != std::string::npos, "the page does not name foot " << foot);
}

}  // namespace

BOOST_GLOBAL_FIXTURE(Fixture);

BOOST_AUTO_TEST_CASE(unitree_a1_stands) { importSimulateAnimate(kRobots[0]); }
BOOST_AUTO_TEST_CASE(unitree_go1_stands) { importSimulateAnimate(kRobots[1]); }
BOOST_AUTO_TEST_CASE(anymal_b_stands) { importSimulateAnimate(kRobots[2]); }
BOOST_AUTO_TEST_CASE(unitree_a1_stands_with_its_fitted_default_gains) {
  importSimulateAnimate(kRobots[0], true);
}
BOOST_AUTO_TEST_CASE(unitree_go1_stands_with_its_fitted_default_gains) {
  importSimulateAnimate(kRobots[1], true);
}
BOOST_AUTO_TEST_CASE(anymal_b_stands_with_its_fitted_default_gains) {
  importSimulateAnimate(kRobots[2], true);
}

// The gains matter: with the walker's K_P = 2 N m/rad, K_D = 0.05 (given in a controller
// file: a general robot's defaults are fitted to it) the A1 does not stand (m g l / (n K_P)
// = 6.7 rad): it collapses onto its trunk within 0.3 s, which simulate's plausibility check
// reports with exit status 1, so the tests above would fail without their gains.
BOOST_AUTO_TEST_CASE(a1_collapses_with_the_walkers_gains) {
  const Robot& r = kRobots[0];
  const fs::path dir = kDir / "a1_soft";
  fs::create_directories(dir);
  const fs::path model = dir / "a1.json";
  const auto imported =
      walker::test::runWalkerIn(dir,
                                {"model", "import-urdf", (kData / "a1" / "a1.urdf").string(),
                                 "--feet", r.feet, "--posture", r.posture, "--out", model.string()},
                                30);
  BOOST_TEST_REQUIRE(imported.status == 0, imported.output);
  std::ofstream(dir / "walker_gains.json") << R"({"gains": {"K_P": 2, "K_D": 0.05}})";
  const auto run = walker::test::runWalkerIn(
      dir,
      {"simulate", "--morphology", model.string(), "--law", "pd", "--duration", "1", "--controller",
       (dir / "walker_gains.json").string(), "--out", "run.csv"},
      60);
  BOOST_TEST(run.status == 1, run.output);
  BOOST_TEST(run.output.find("FAILED: the run is not physically plausible") != std::string::npos,
             run.output);
  // It lands on its trunk (whole-body contact): the first criterion it fails.
  BOOST_TEST(run.output.find("implausible: body base on the ground, carrying") != std::string::npos,
             run.output);
}
