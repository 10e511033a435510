// A law of your own, registered through the public API and verified as the paper's laws
// are: law (22) with the joint-error dissipation a_j = eᵀK_j e drawn through the PSS,
//   τ = K_P e - K_D q̇ + v σ,   σ = m g ż_c - a_j.
// Its claim, declared here (the paper has none for it), follows from the power balance
// Q' = -q̇ᵀK_D q̇ + σ + Π + P_c - m g ż_c of Q = KE + ½eᵀK_P e (regulation, q̇_d = 0):
//   closure ΔQ + D_j + A_j - W_c - Π = 0, and passivity ΔQ <= W_c (+ Π).
// It is registered with a reference function written from that equation (for the torque
// replay), then run through a small verification suite with verify::runVerify: the host
// runs it on the arachnid preset and every check that applies judges it.
// Usage: own_law [OUT_DIR]  (default own-law-out).  Exits with runVerify's status.
#include <walker/controller/law_table.hpp>
#include <walker/controller/pss.hpp>
#include <walker/verification/runner.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace control = walker::control;

// The law, from the building blocks every built-in law uses.
void dampedGravity(const control::LawParams& p, const control::Measurement& m,
                   const control::LawState&, control::Evaluation& out) {
  control::jointPd(p.gains, m, 1.0, out);  // e, τ_rest = K_P e - K_D q̇, ½eᵀK_P e, q̇ᵀK_D q̇
  out.a_j = out.e.cwiseAbs2().dot(p.gains.K_j);
  control::applyPss(p.pss, m.mgzdot() - out.a_j, m, out);  // v, σ, τ = τ_rest + v σ
}

// Its reference for the replay, written from the equation, apart from the law's code.
control::ReferenceTorque dampedGravityReference(const control::LawParams& p,
                                                const control::Measurement& m,
                                                const control::LawState&) {
  const control::Gains& g = p.gains;
  const int n = m.jointCount();
  double a_j = 0, scale = 0;
  for (int k = 0; k < n; ++k) a_j += g.K_j[k] * (m.q_des[k] - m.q[k]) * (m.q_des[k] - m.q[k]);
  const double sigma = m.mass * m.g * m.v_c[2] - a_j;
  Eigen::VectorXd v(n);
  control::pssVector(p.pss, m.qdot, v);  // the PSS vector of the form the suite asks for
  const double S = control::pssSigmaBound(p.pss.budget, v);
  const double sigma_applied = std::max(-S, std::min(S, sigma));
  control::ReferenceTorque r;
  r.tau.resize(n);
  for (int k = 0; k < n; ++k) {
    const double pd = g.K_P[k] * (m.q_des[k] - m.q[k]), damp = g.K_D[k] * m.qdot[k];
    r.tau[k] = pd - damp + v[k] * sigma_applied;
    scale = std::max(scale, std::abs(pd) + std::abs(damp));
  }
  r.scale = scale + v.cwiseAbs().maxCoeff() * (std::abs(m.mass * m.g * m.v_c[2]) + a_j);
  return r;
}

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path out = argc > 1 ? argv[1] : "own-law-out";

  control::LawInfo info;
  info.model_free = true;  // reads q, q̇, m, v_c: no model quantity
  info.tracking = false;
  info.has_pss = true;
  info.kind = "model-free, regulation (your own)";
  info.sigma = "m g zdot_c - a_j";
  info.terms = "(none)";
  info.claim.kind = control::Claim::Kind::passivity;
  info.claim.closure_supply = control::Supply::W_c;
  info.claim.A_j = true;
  info.claim.literal_supply = control::Supply::W_c;
  info.claim.literal = "dQ <= W_c";
  info.claim.accounted = "dQ <= W_c + Pi";
  const control::LawId id =
      control::registerLaw("damped-gravity", info, dampedGravity, dampedGravityReference);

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
