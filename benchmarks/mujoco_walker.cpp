// walker-mujoco-bench: the work-precision study of walker-bench --work-precision with
// MuJoCo (Debian's libmujoco-dev 2.2.2) run in the same rounds, on the same robot and the
// same pure law.  The robot is the project's URDF export (model::toUrdf) loaded by MuJoCo,
// saved as MJCF, given a free joint on the root link (trunk_middle) and a floor plane;
// its sphere feet touch the floor through MuJoCo's own soft contact (default solref and
// solimp, friction 1).  The law is controller/laws.hpp's, called through control::evaluate
// on a control::Measurement filled from mjData once every control period (1 ms), the
// torque applied as qfrc_applied and held over the period.  Errors are against MuJoCo's
// own finest run (RK4 at 5 µs); the cases are the sampled ones (MuJoCo has no other mode).
//
//   walker-mujoco-bench [the options of walker-bench --work-precision]
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/benchmarks/work_precision.hpp>
#include <walker/core/constants.hpp>
#include <walker/model/robot.hpp>
#include <walker/model/urdf.hpp>

namespace fs = std::filesystem;
using namespace walker;
using bench::WpCase;
using bench::WpOutcome;
using bench::WpSetting;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void replaceOnce(std::string& s, const std::string& what, const std::string& with) {
  const auto at = s.find(what);
  if (at == std::string::npos)
    throw std::runtime_error("walker-mujoco-bench: MuJoCo's MJCF has no '" + what + "'");
  s.replace(at, what.size(), with);
}

/// The walker as an MJCF model: the URDF export, loaded and saved by MuJoCo, then a free
/// joint on the root link, a floor, the integrator and step, gravity kGravity.
struct MjWalker {
  mjModel* m = nullptr;
  std::vector<int> qadr, dadr;  // per joint, the robot's order
  int base_qadr = 0, base_dadr = 0, root_body = 0;
  ~MjWalker() {
    if (m) mj_deleteModel(m);
  }
};

std::unique_ptr<MjWalker> buildModel(const model::Morphology& morph, int integrator, double step) {
  const fs::path dir = fs::temp_directory_path() / ("walker-mujoco-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string urdf = model::toUrdf(morph);
  // Keep every link a body (no fusing, no inertia rebalancing) and drop the visuals.
  const auto robot = urdf.find('>', urdf.find("<robot"));
  urdf.insert(robot + 1, "<mujoco><compiler discardvisual=\"true\" fusestatic=\"false\" "
                         "balanceinertia=\"false\"/></mujoco>");
  std::ofstream(dir / "walker.urdf") << urdf;
  char err[1000] = "";
  mjModel* from_urdf = mj_loadXML((dir / "walker.urdf").c_str(), nullptr, err, sizeof err);
  if (!from_urdf) throw std::runtime_error(std::string("MuJoCo could not load the URDF: ") + err);
  mj_saveLastXML((dir / "walker.xml").c_str(), from_urdf, err, sizeof err);
  mj_deleteModel(from_urdf);
  std::string xml = slurp(dir / "walker.xml");
  const model::Robot robot_desc = model::toRobot(morph);
  const std::string root = "<body name=\"" + robot_desc.bodies.front().name + "\"";
  const auto body = xml.find(root);
  if (body == std::string::npos) throw std::runtime_error("walker-mujoco-bench: no root body in the MJCF");
  xml.insert(xml.find('>', body) + 1, "<freejoint name=\"base\"/>");
  replaceOnce(xml, "<worldbody>", "<worldbody><geom name=\"floor\" type=\"plane\" size=\"0 0 1\"/>");
  std::ostringstream opt;
  opt.precision(17);
  opt << "<option timestep=\"" << step << "\" integrator=\""
      << (integrator == mjINT_RK4 ? "RK4" : integrator == mjINT_IMPLICIT ? "implicit" : "Euler")
      << "\" gravity=\"0 0 " << -kGravity << "\"/>";
  replaceOnce(xml, "<worldbody>", opt.str() + "<worldbody>");
  std::ofstream(dir / "walker-free.xml") << xml;
  auto w = std::make_unique<MjWalker>();
  w->m = mj_loadXML((dir / "walker-free.xml").c_str(), nullptr, err, sizeof err);
  fs::remove_all(dir);
  if (!w->m) throw std::runtime_error(std::string("MuJoCo could not load the MJCF: ") + err);
  for (const std::string& name : robot_desc.jointNames()) {
    const int j = mj_name2id(w->m, mjOBJ_JOINT, name.c_str());
    if (j < 0) throw std::runtime_error("walker-mujoco-bench: MuJoCo's model has no joint " + name);
    w->qadr.push_back(w->m->jnt_qposadr[j]);
    w->dadr.push_back(w->m->jnt_dofadr[j]);
  }
  const int base = mj_name2id(w->m, mjOBJ_JOINT, "base");
  w->base_qadr = w->m->jnt_qposadr[base];
  w->base_dadr = w->m->jnt_dofadr[base];
  w->root_body = w->m->jnt_bodyid[base];
  return w;
}

int integratorOf(const std::string& name) {
  if (name == "mujoco-euler") return mjINT_EULER;
  if (name == "mujoco-rk4") return mjINT_RK4;
  if (name == "mujoco-implicit") return mjINT_IMPLICIT;
  throw std::invalid_argument("walker-mujoco-bench: integrator '" + name + "'");
}

std::vector<WpSetting> mjSettings(const WpCase& c) {
  std::vector<WpSetting> s;
  if (c.mode != host::Mode::sampled) return s;
  for (const char* i : {"mujoco-euler", "mujoco-implicit", "mujoco-rk4"})
    for (double h : bench::fixedSteps()) {
      WpSetting st;
      st.integrator = i;
      st.step = h;
      s.push_back(st);
    }
  return s;
}

WpSetting mjFinest(const WpCase&, bool floor) {
  WpSetting st;
  st.integrator = "mujoco-rk4";
  st.step = floor ? 1e-5 : 5e-6;
  return st;
}

WpOutcome mjRun(const model::Morphology& morph, const WpCase& c, const WpSetting& st, double max_wall) {
  const auto w = buildModel(morph, integratorOf(st.integrator), st.step);
  const mjModel* m = w->m;
  mjData* d = mj_makeData(m);
  const int n = morph.jointCount();
  const bench::WpStart start = bench::wpStart(morph, c);
  // Simbody's base: q = (quaternion, origin), u = [ω; v] in Ground.  MuJoCo's free joint:
  // qpos = (origin, quaternion w x y z), qvel = [v in the world; ω in the body frame].
  for (int k = 0; k < 3; ++k) d->qpos[w->base_qadr + k] = start.p[k];
  for (int k = 0; k < 4; ++k) d->qpos[w->base_qadr + 3 + k] = start.quat[k];
  mjtNum R[9], w_world[3] = {start.base_u[0], start.base_u[1], start.base_u[2]}, w_body[3];
  mju_quat2Mat(R, d->qpos + w->base_qadr + 3);
  mju_mulMatTVec(w_body, R, w_world, 3, 3);
  for (int k = 0; k < 3; ++k) {
    d->qvel[w->base_dadr + k] = start.base_u[3 + k];
    d->qvel[w->base_dadr + 3 + k] = w_body[k];
  }
  for (int k = 0; k < n; ++k) {
    d->qpos[w->qadr[k]] = start.q[k];
    d->qvel[w->dadr[k]] = start.u[k];
  }
  const control::LawParams law = bench::wpLawParams(morph, c);
  control::validate(law, n);
  control::Measurement meas(n, morph.footCount());
  for (int k = 0; k < n; ++k) meas.q_des[k] = morph.posture[k];
  meas.qdot_des.setZero();
  meas.mass = mj_getTotalmass(m);
  meas.g = kGravity;
  control::LawState law_state;
  control::Evaluation ev(n);
  std::vector<mjtNum> s_z(m->nv, 0.0), Ms_z(m->nv, 0.0);
  s_z[w->base_dadr + 2] = 1;  // the free joint's translation along z (world frame)

  WpOutcome o;
  const double period = 1e-3;
  const long controls = std::lround(c.duration / period);
  const long every = std::lround(c.interval / period);
  const long sub = std::lround(period / st.step);
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = bench::cpuSeconds();
  auto record = [&](double t) {
    o.t.push_back(t);
    const mjtNum* x = d->xpos + 3 * w->root_body;
    o.p.push_back({x[0], x[1], x[2]});
    std::vector<double> q(n);
    for (int k = 0; k < n; ++k) q[k] = d->qpos[w->qadr[k]];
    o.q.push_back(std::move(q));
  };
  o.finished = true;
  for (long j = 0; j <= controls; ++j) {
    const double t = j * period;
    // This instant's kinematics (mj_step leaves those of the step's start in mjData):
    // body poses and CoM frames, the mass matrix (pd's G_j), the CoM velocity (eq22).
    mj_kinematics(m, d);
    mj_comPos(m, d);
    if (j % every == 0) record(t);
    if (j == controls) break;
    // The measurement the pure laws read (pd: G_j; eq22: m g ż_c and q̇).
    meas.t = t;
    for (int k = 0; k < n; ++k) {
      meas.q[k] = d->qpos[w->qadr[k]];
      meas.qdot[k] = d->qvel[w->dadr[k]];
    }
    mj_comVel(m, d);
    mj_subtreeVel(m, d);
    for (int k = 0; k < 3; ++k) meas.v_c[k] = d->subtree_linvel[3 * w->root_body + k];
    mj_crb(m, d);
    mj_mulM(m, d, Ms_z.data(), s_z.data());
    for (int k = 0; k < n; ++k) meas.G_j[k] = kGravity * Ms_z[w->dadr[k]];
    control::evaluate(law, meas, law_state, ev);
    for (int k = 0; k < n; ++k) d->qfrc_applied[w->dadr[k]] = ev.tau[k];
    for (long s = 0; s < sub; ++s) mj_step(m, d);
    o.steps += sub;
    if (!std::isfinite(d->qpos[w->base_qadr + 2])) {
      o.finished = false;
      o.stop = "non-finite state";
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() > max_wall) {
      o.finished = false;
      o.stop = "wall-time budget";
      break;
    }
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  o.cpu = bench::cpuSeconds() - cpu0;
  mj_deleteData(d);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  static const bench::WpSimulator mujoco{"mujoco", mjSettings, mjFinest, mjRun};
  try {
    return bench::workPrecisionMain(argc, argv, &mujoco);
  } catch (const std::exception& e) {
    std::cerr << "walker-mujoco-bench: " << e.what() << "\n";
    return 1;
  }
}
