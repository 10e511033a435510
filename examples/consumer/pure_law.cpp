// The pure control core from the installed package: one evaluation of the joint PD law on
// a measurement filled by hand (no Simbody).  Exits 0 when τ = K_P e, as it must with no
// joint rate and no gravity term.
#include <walker/controller/laws.hpp>

#include <cmath>
#include <iostream>

int main() {
  using namespace walker::control;
  const int n = 3;
  Measurement m(n, 2);
  m.q << 0.1, -0.2, 0.3;
  m.q_des << 0.2, -0.1, 0.0;
  m.qdot.setZero();
  m.qdot_des.setZero();
  m.G_j.setZero();
  LawParams p;
  p.id = LawId::pd;
  p.gains = Gains::defaults(n);
  validate(p, n);
  Evaluation e(n);
  evaluate(p, m, LawState{}, e);
  const double error = (e.tau - p.gains.K_P.cwiseProduct(m.q_des - m.q)).cwiseAbs().maxCoeff();
  std::cout << "pd: tau = " << e.tau.transpose() << " N m (|tau - K_P e| = " << error << ")\n";
  for (LawId id : paperLaws())
    std::cout << "  " << toString(id) << ": " << lawInfo(id).claim.literal << "\n";
  return error < 1e-15 ? 0 : 1;
}
