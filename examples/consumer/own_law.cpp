// A law of your own, registered through the public API and verified as the paper's laws
// are: the damped-gravity law (damped_gravity.hpp), registered with its reference function
// (for the torque replay), then run through a small verification suite with
// verify::runVerify: the host runs it on the arachnid preset and every check that applies
// judges it.  (my_law.cpp packs the same law as a plugin for the walker command.)
// Usage: own_law [OUT_DIR]  (default own-law-out).  Exits with runVerify's status.
#include "damped_gravity.hpp"

#include <walker/verification/runner/runner.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace control = walker::control;

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path out = argc > 1 ? argv[1] : "own-law-out";

  const control::LawId id =
      control::registerLaw("damped-gravity", damped_gravity::info(), damped_gravity::evaluate,
                           damped_gravity::reference);

  // A small suite naming it: 3 stance trials of 0.5 s, sampled at 4 kHz, as the ci suite runs.
  fs::create_directories(out);
  const fs::path suite = out / "suite.json";
  std::ofstream(suite) << R"({
  "name": "own-law", "master_seed": 7, "morphology": "arachnid",
  "laws": ["damped-gravity"],
  "run": {"duration": 0.5, "output_interval": 0.01, "integrator": "rk-merson",
          "accuracy": 1e-6, "mode": "sampled", "rate_hz": 4000, "pss": "regularized",
          "eps": 0.01, "pss_budget": 0, "law36_budget": 1.5,
          "max_steps": 2000000, "max_wall_seconds": 120},
  "families": [{"name": "stance", "trials": 3, "joint_range": 0.05, "tilt_deg": 3,
                "base_speed": 0.1, "base_rate": 0.3, "joint_rate": 1.0, "lift": [0, 0]}],
  "tracking": {"amplitude": 0.05, "frequency": [0.5, 1.5]},
  "gas": {"e_tol": 0.02, "u_tol": 0.05},
  "expect": {"literal": [], "gas": []},
  "convergence": {"laws": [], "trials": 1, "duration": 0.3, "eps": [], "eps_integrator": "cpodes",
                  "eps_accuracy": 1e-8, "rates": [], "rate_pss": "paper",
                  "rate_integrator": "rk-merson", "rate_accuracy": 1e-6}
})";
  walker::verify::VerifyOptions vo;
  vo.suite = suite.string();
  vo.out_dir = (out / "verify").string();
  vo.progress = false;
  const int status = walker::verify::runVerify(vo, std::cout);
  std::cout << "law " << control::toString(id) << " (registered, id "
            << static_cast<int>(id) << "): runVerify status " << status << "\n";
  return status;
}
