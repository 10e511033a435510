// The Python module `walker` (its compiled part, walker._walker): load a model file or
// preset, simulate it under a law (the CSV's columns as numpy arrays), run a suite (its
// rows), evaluate a law on a measurement.  Python owns nothing here: every call builds what
// it needs from its arguments, as the `walker` command does, and errors come back as
// Python's ValueError with the command's own messages.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/model/morphology.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/simulation/run_spec.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace py = pybind11;
using namespace walker;

namespace {

py::dict modelInfo(const std::string& source) {
  const model::Morphology m = model::loadMorphology(source);
  py::dict d;
  d["name"] = m.name;
  d["kind"] = m.isRobot() ? "robot" : "walker";
  d["mass"] = m.totalMass();
  d["joints"] = m.jointNames();
  d["bodies"] = sim::bodyNames(m);
  return d;
}

/// The run's CSV, as `walker simulate --out` writes it, turned into one numpy array per
/// column.
py::dict columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  std::vector<std::vector<double>> cols(names.size());
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::string field;
    for (std::size_t c = 0; c < names.size() && std::getline(r, field, ','); ++c)
      cols[c].push_back(std::stod(field));
  }
  py::dict d;
  for (std::size_t c = 0; c < names.size(); ++c)
    d[py::str(names[c])] = py::array_t<double>(static_cast<py::ssize_t>(cols[c].size()),
                                               cols[c].data());
  return d;
}

py::dict simulate(const std::string& morphology, const std::string& law, double duration,
                  const std::string& mode, double rate_hz, double output_interval,
                  double accuracy, const std::string& controller, double max_wall_seconds) {
  const model::Morphology morph = model::loadMorphology(morphology);
  verify::RunSpec spec;
  spec.law = control::parseLawId(law);
  spec.mode = host::parseMode(mode);
  spec.rate_hz = rate_hz;
  spec.duration = duration;
  spec.output_interval = output_interval;
  spec.accuracy = accuracy;
  spec.max_wall_seconds = max_wall_seconds;
  if (!controller.empty()) {
    const verify::ControllerFile cf = verify::loadControllerFile(controller, morph.jointCount());
    spec.gains = cf.gains;
    spec.law36 = cf.law36;
  } else {
    spec.gains = verify::defaultController(morph, verify::controlPeriod(spec)).gains;
  }
  const verify::RunSetup setup = verify::runSetup(spec, morph.jointCount());
  sim::Simulation simulation(morph, setup.host, setup.sim, setup.mechanics);
  std::ostringstream csv;
  sim::CsvWriter writer(csv, simulation.model(), simulation.host().options().law.id);
  sim::RunResult r;
  {
    py::gil_scoped_release free;  // the run is C++ only
    r = simulation.run([&](const sim::Sample& s) { writer.write(s); });
  }
  py::dict d;
  d["columns"] = columns(csv.str());
  d["finished"] = r.finished;
  d["stop_reason"] = r.stop_reason;
  d["t_end"] = r.t_end;
  d["steps"] = r.steps;
  d["wall_seconds"] = r.wall_seconds;
  return d;
}

int verifySuite(const std::string& suite, const std::string& out,
                const std::vector<std::string>& laws, int trials, const std::string& morphology,
                int threads, bool convergence) {
  verify::VerifyOptions vo;
  vo.suite = suite;
  vo.out_dir = out;
  for (const std::string& l : laws) vo.laws.push_back(control::parseLawId(l));
  if (trials >= 0) vo.trials = trials;
  if (!morphology.empty()) vo.morphology = morphology;
  vo.threads = threads;
  vo.convergence = convergence;
  vo.progress = false;
  std::ostringstream log;
  int status;
  {
    py::gil_scoped_release free;
    status = verify::runVerify(vo, log);
  }
  return status;
}

py::dict evaluateLaw(const std::string& law, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const Eigen::VectorXd& q_des, const Eigen::VectorXd& qdot_des, double mass,
                     const Eigen::Vector3d& v_c, const Eigen::VectorXd& JcT_fg) {
  const int n = static_cast<int>(q.size());
  control::LawParams p;
  p.id = control::parseLawId(law);
  p.gains = control::Gains::defaults(n);
  control::validate(p, n);
  control::Measurement m(n, 0);
  if (qdot.size() != n || q_des.size() != n || qdot_des.size() != n ||
      (JcT_fg.size() != 0 && JcT_fg.size() != n))
    throw std::invalid_argument("evaluate: q, qdot, q_des, qdot_des (and JcT_fg) must all have " +
                                std::to_string(n) + " entries");
  m.q = q;
  m.qdot = qdot;
  m.q_des = q_des;
  m.qdot_des = qdot_des;
  m.mass = mass;
  m.v_c = v_c;
  if (JcT_fg.size()) m.JcT_fg = JcT_fg;
  control::Evaluation e(n);
  control::evaluate(p, m, control::LawState{}, e);
  py::dict d;
  d["tau"] = e.tau;
  d["tau_rest"] = e.tau_rest;
  d["tau_pss"] = e.tau_pss;
  d["sigma"] = e.sigma;
  d["pss_active"] = e.pss_active;
  return d;
}

}  // namespace

PYBIND11_MODULE(_walker, m) {
  m.doc() = "The Metamorphic Walker's controllers on Simbody, and their verification";
  py::register_exception<std::invalid_argument>(m, "InputError", PyExc_ValueError);
  py::register_exception<model::MorphologyError>(m, "ModelError", PyExc_ValueError);
  m.def("laws", &control::lawNames, "The law ids, built in and registered");
  m.def("model", &modelInfo, py::arg("morphology"),
        "A preset or model file: its name, kind, mass, joints and bodies");
  m.def("simulate", &simulate, py::arg("morphology") = "arachnid", py::arg("law") = "pd",
        py::arg("duration") = 1.0, py::arg("mode") = "continuous", py::arg("rate_hz") = 4000.0,
        py::arg("output_interval") = 0.01, py::arg("accuracy") = 1e-6,
        py::arg("controller") = "", py::arg("max_wall_seconds") = 3600.0,
        "Simulates; returns {'columns': {name: numpy array}, 'finished', 'stop_reason', ...}");
  m.def("_verify", &verifySuite, py::arg("suite"), py::arg("out"), py::arg("laws"),
        py::arg("trials"), py::arg("morphology"), py::arg("threads"), py::arg("convergence"));
  m.def("evaluate", &evaluateLaw, py::arg("law"), py::arg("q"), py::arg("qdot"),
        py::arg("q_des"), py::arg("qdot_des"), py::arg("mass"), py::arg("v_c"),
        py::arg("JcT_fg") = Eigen::VectorXd(),
        "Evaluates a law with its default gains on a measurement; returns tau and the PSS terms");
}
