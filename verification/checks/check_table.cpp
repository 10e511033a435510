// The check table (checks.hpp): the built-in checks' rows (kChecks) and the registered
// ones, each row's gating policy, the results' members, and runChecks, which runs the
// table over one trial's samples.  The checks themselves are checks.cpp's.
#include <walker/verification/checks/checks.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/core/demand.hpp>
#include <walker/verification/checks/checks_internal.hpp>
#include <walker/verification/oracle/paper_claims.hpp>

namespace walker::verify {

using detail::checkClaims;
using detail::checkClosure;
using detail::checkExpectation;
using detail::checkGas;
using detail::checkLaw36;
using detail::checkLyapunovAccounted;
using detail::checkLyapunovLiteral;
using detail::checkMeasurement;
using detail::checkPassivityAccounted;
using detail::checkPassivityLiteral;
using detail::checkPhysics;
using detail::checkPiCauses;
using detail::checkPlausible;
using detail::checkPss;
using detail::checkRates;
using detail::checkReplay;
using detail::estimate;
using detail::maxAbs;
using detail::since;
using detail::supplyOf;

namespace {

using control::Claim;
using control::Supply;

/// The literal deficit over the trial and from the settling time on (a finding beside the
/// literal checks, read by the expectation).
void literalDeficit(const CheckContext& x, TrialChecks& out) {
  double deficit = 0, at_settle = std::numeric_limits<double>::quiet_NaN(), settled = 0;
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const double t = x.samples[i].t, excess = x.since(i).Q_excess;
    deficit = std::max(deficit, excess);
    // The value at the first sample at or after the settling time, and the largest deficit
    // since then.
    if (!(t >= x.opt.settle)) continue;
    if (std::isnan(at_settle)) at_settle = excess;
    settled = std::max(settled, excess - at_settle);
  }
  out.literal_deficit = deficit;
  out.literal_deficit_settled = settled;
}

using Base = CheckGating::Base;
using Rule = ToleranceRule;

std::vector<CheckInfo>& registry() {
  static std::vector<CheckInfo> table(kChecks.begin(), kChecks.end());
  return table;
}

bool gated(const CheckGating& g, const CheckContext& x, bool literal_gates, bool gas_gates) {
  const bool base = g.base == Base::always ||
                    (g.base == Base::literal_expected && literal_gates) ||
                    (g.base == Base::gas_expected && gas_gates);
  return base && !(g.estimate_ungates && x.doubling) && !(g.ideal_claim && x.opt.realistic) &&
         !(g.law_as_written && x.opt.negative_control);
}

}  // namespace

// name, member, what it catches, gating {base, estimate ungates, ideal claim, law as written},
// tolerance rule, column {header, width}, function.
const std::array<CheckInfo, kBuiltinCheckCount> kChecks = {{
    {"physics", &TrialChecks::physics,
     "a simulator set-up that loses or invents energy: a force left out of W_act or W_c",
     {Base::always, true, false, false}, Rule::integration, {"physics"}, checkPhysics},
    {"closure", &TrialChecks::closure,
     "a law or ledger whose power balance does not close: a wrong σ, a dropped term, a ledger "
     "term left out",
     {Base::always, true, false, false}, Rule::integration, {"closure"}, checkClosure},
    {"claims", &TrialChecks::claims,
     "a law that declares a claim (supply, storage, closure terms, equation) other than the "
     "paper's",
     {Base::always, false, false, true}, Rule::criterion, {"claims"}, checkClaims},
    {"measurement", &TrialChecks::measurement,
     "a host that measures G, h, J_cᵀf_g, v_c or the contact forces wrongly (against calcM "
     "and dense Jacobians)",
     {Base::always, false, false, false}, Rule::rounding, {"meas"}, checkMeasurement},
    {"replay", &TrialChecks::replay,
     "a host that applies a torque other than the law's: a held torque never written, a law "
     "that is not its equation",
     {Base::always, false, false, true}, Rule::rounding, {"replay"}, checkReplay},
    {"pss", &TrialChecks::pss,
     "a PSS vector without q̇ᵀv = 1 where the PSS is active, a PSS switched off, a budget "
     "exceeded",
     {Base::always, false, false, true}, Rule::rounding, {"pss"}, checkPss},
    {"pi_causes", &TrialChecks::pi_causes,
     "a Π that no cause explains: ε loss while the PSS is active, budget loss within the "
     "budget, hold loss in continuous mode, parts that do not sum to Π",
     {Base::always, true, false, true}, Rule::integration, {"pi-cause"}, checkPiCauses},
    {"rates", &TrialChecks::rates,
     "a wrong a_f, a_j or a_c formula, or a ledger that integrates something else (a_f, a_j, "
     "a_c, Q_excess's max(0, Q̇ - s))",
     {Base::always, false, false, true}, Rule::rounding, {"rates"}, checkRates},
    // κ's range has a rounding tolerance, U⁺'s the integration one (which decides the policy).
    {"law36", &TrialChecks::law36,
     "(36)'s κ leaving [κ_min, 1], or withheld dissipation that κ could have paid and did not",
     {Base::always, true, false, true}, Rule::integration, {"law36"}, checkLaw36},
    {"plausible", &TrialChecks::plausible,
     "a robot that is not physically plausible: a body through the floor, a foot sunk past its "
     "centre, a joint past its limit, the base collapsed, a foot sliding in stance",
     {Base::always, false, false, false}, Rule::criterion, {"plausib"}, checkPlausible},
    {"passivity_literal", &TrialChecks::passivity_literal,
     "the paper's passivity claim as stated (a finding: Π and W_rot explain a failure)",
     {Base::literal_expected, false, true, false}, Rule::integration, {"literal", 9},
     checkPassivityLiteral},
    {"passivity_accounted", &TrialChecks::passivity_accounted,
     "the claim with Π joining the supply; implied by closure",
     {Base::always, true, true, true}, Rule::integration, {"accounted", 9},
     checkPassivityAccounted},
    {"lyapunov_literal", &TrialChecks::lyapunov_literal,
     "the paper's V non-increasing as stated (a finding: Π, W_rot and U+ explain a failure)",
     {Base::literal_expected, false, true, false}, Rule::integration, {"literal", 9},
     checkLyapunovLiteral},
    {"lyapunov_accounted", &TrialChecks::lyapunov_accounted,
     "V - Π - W_rot - U+ non-increasing; implied by closure",
     {Base::always, true, true, true}, Rule::integration, {"accounted", 9},
     checkLyapunovAccounted},
    {"gas", &TrialChecks::gas_verdict,
     "the stability claims (8), (10), (15), (27), (36) observed: does the motion die out, and "
     "is the rest the desired equilibrium? A finding unless the suite's `expect` gates it",
     {Base::gas_expected, false, true, false}, Rule::criterion, {"GAS", 6}, checkGas},
    {"expectation", &TrialChecks::expectation,
     "an experiment whose claim did not come out as it must (a control that no longer fails, "
     "a fix that no longer holds)",
     {Base::always, false, false, false}, Rule::criterion, {}, checkExpectation},
}};

void CheckResult::add(double violation, double tolerance, double t) {
  ran = true;
  const double m = (tolerance - violation) / tolerance;
  if (!(m >= margin)) {  // also catches NaN: a NaN violation is the worst of all
    margin = std::isnan(m) ? -std::numeric_limits<double>::infinity() : m;
    worst = violation;
    tol = tolerance;
    t_worst = t;
  }
  pass = margin >= 0;
}

const std::vector<CheckInfo>& checkTable() { return registry(); }

const CheckInfo& checkInfo(CheckId id) {
  const std::vector<CheckInfo>& t = checkTable();
  WALKER_DEMAND(index(id) < t.size(), "check id " + std::to_string(index(id)) + " of " +
                                          std::to_string(t.size()));
  return t[index(id)];
}

std::optional<CheckId> findCheckId(const std::string& name) {
  const std::vector<CheckInfo>& t = checkTable();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i].name == name) return static_cast<CheckId>(i);
  return std::nullopt;
}

CheckId registerCheck(CheckInfo info) {
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("registerCheck '" + info.name + "': " + why);
  };
  if (info.name.empty()) refuse("a check needs a name");
  if (findCheckId(info.name)) refuse("a check of that name exists");
  if (!info.run) refuse("a check needs a function");
  if (info.member) refuse("a registered check's result is kept by id, not in a member");
  if (info.gating.estimate_ungates && info.tolerance != ToleranceRule::integration)
    refuse("only a check with the integration tolerance rule is ungated by its estimate");
  registry().push_back(std::move(info));
  return static_cast<CheckId>(registry().size() - 1);
}

const CheckResult& TrialChecks::at(CheckId id) const {
  const CheckInfo& k = checkInfo(id);
  if (k.member) return this->*k.member;
  static const CheckResult kNotRun;
  const std::size_t i = index(id) - kBuiltinCheckCount;
  return i < registered.size() ? registered[i] : kNotRun;
}

CheckResult& TrialChecks::at(CheckId id) {
  const CheckInfo& k = checkInfo(id);
  if (k.member) return this->*k.member;
  const std::size_t i = index(id) - kBuiltinCheckCount;
  if (i >= registered.size()) registered.resize(i + 1);
  return registered[i];
}

void ungateEnergyChecks(TrialChecks& c) {
  for (std::size_t i = 0; i < checkTable().size(); ++i)
    if (checkTable()[i].gating.estimate_ungates) c.at(static_cast<CheckId>(i)).gating = false;
}

bool TrialChecks::gatingPassed() const {
  for (std::size_t i = 0; i < checkTable().size(); ++i) {
    const CheckResult& r = at(static_cast<CheckId>(i));
    if (r.ran && r.gating && !r.pass) return false;
  }
  return true;
}

CheckResult& RowChecks::operator[](CheckId id) {
  WALKER_DEMAND(index(id) < checkTable().size(), "a row's check id beyond the check table");
  if (by_id_.size() <= index(id)) by_id_.resize(index(id) + 1);
  if (!by_id_[index(id)]) by_id_[index(id)].emplace();
  return *by_id_[index(id)];
}

const CheckResult* RowChecks::find(CheckId id) const {
  return index(id) < by_id_.size() && by_id_[index(id)] ? &*by_id_[index(id)] : nullptr;
}

bool RowChecks::empty() const {
  for (const auto& c : by_id_)
    if (c) return false;
  return true;
}

std::vector<CheckId> RowChecks::ids() const {
  std::vector<CheckId> out;
  for (std::size_t i = 0; i < by_id_.size(); ++i)
    if (by_id_[i]) out.push_back(static_cast<CheckId>(i));
  return out;
}

std::string registeredLawNote(control::LawId id) {
  const control::LawEntry& e = control::lawEntry(id);
  if (e.builtin) return "";
  return "Law " + e.name + " is " + e.origin + " (control::registerLaw), not a law of "
         "the paper: closure and its literal and accounted claims are judged with the claim "
         "declared by the user, not the paper's (" + std::string(e.info.claim.literal) +
         "); the claims check is not applicable (not a law of the paper); " +
         (e.reference ? "the replay runs against the reference function it was registered with."
                      : "the replay check does not run: it was registered without a reference "
                        "function.");
}

double closureResidual(const Claim& c, const sim::Sample& s0, const sim::Sample& s) {
  const host::Ledger d = since(s0, s);
  // The joints' stops and the bodies' ground contact are the robot's, outside every law's
  // balance: external supplies (W_ext).
  double r = s.storage() - s0.storage() + d.D_j - supplyOf(c.closure_supply, d) - d.Pi - d.W_ext();
  if (c.A_f) r += d.A_f;
  if (c.A_j) r += d.A_j;
  if (c.A_c) r += d.A_c;
  if (c.W_rot) r -= d.W_rot;
  if (c.U) r -= d.U;
  return r;
}

double closureScale(const Claim& c, const sim::Sample& s0, const sim::Sample& s) {
  const host::Ledger d = since(s0, s);
  return maxAbs({s.storage(), s0.storage(), d.D_j, supplyOf(c.closure_supply, d), d.Pi, d.W_ext(),
                 c.A_f ? d.A_f : 0, c.A_j ? d.A_j : 0, c.A_c ? d.A_c : 0,
                 c.W_rot ? d.W_rot : 0, c.U ? d.U : 0});
}

double CheckContext::tolerance(double scale, std::size_t i) const {
  if (doubling) return toleranceWith(step_error_closure[i], scale);
  return opt.factor * opt.accuracy * std::max(opt.energy_scale, scale);
}

double CheckContext::toleranceWith(double estimate, double scale) const {
  return estimate + opt.rounding * std::max(opt.energy_scale, scale);
}

host::Ledger CheckContext::since(std::size_t i) const {
  return detail::since(samples.front(), samples[i]);
}

TrialChecks runChecks(const control::LawInfo& law, const std::vector<sim::Sample>& samples,
                      const CheckOptions& opt, bool literal_gates, bool gas_gates) {
  if (samples.size() < 2) throw std::invalid_argument("runChecks: fewer than two samples");
  if (law.claim.kind != Claim::Kind::none &&
      opt.law.gains.K_P.size() != static_cast<Eigen::Index>(samples.front().q.size()))
    throw std::invalid_argument(
        "runChecks: CheckOptions::law has K_P for " + std::to_string(opt.law.gains.K_P.size()) +
        " joints, the samples " + std::to_string(samples.front().q.size()) +
        ": set it to the law as it ran (the host's options().law), whose gains the checks "
        "recompute the rates and the spring's power with");
  // A built-in law is judged by the paper's claim, not by its own declaration; a registered
  // law has no claim in the paper, and is judged by the one it declares.
  const control::LawEntry& entry = control::lawEntry(law.id);
  CheckContext x{law, entry, entry.builtin ? paperClaim(law.id) : law.claim, samples, opt, false,
                 {}, {}, {}};
  // Fixed steps with step doubling (rk-merson-fixed): a balance's tolerance is the run's
  // own estimate of its integration error up to the sample, Σ over the output intervals of
  // |the balance's change by the (2h result - h result) of their hold intervals|, plus
  // rounding.  Physics and closure have their own; the Lyapunov checks, which compare
  // consecutive samples, the estimate of their own balance over the last output interval;
  // the other balance checks that of closure.  The estimate is not a bound (it falls short
  // where a foot touches down inside a hold interval), so these checks are reported and do
  // not gate (docs/theory.md section 5.3); the suites refuse fixed steps altogether.
  x.doubling = samples.front().has_step_error;
  if (x.doubling) {
    const sim::Sample zero;
    double physics = 0, closure = 0, excess = 0;
    for (const sim::Sample& s : samples) {
      if (!s.has_step_error)
        throw std::invalid_argument("runChecks: sample at t = " + std::to_string(s.t) +
                                    " has no step-doubling error estimate, the first has");
      physics += estimate(s, [](const sim::Sample& v) { return v.physicsEnergy(); });
      closure += estimate(s, [&](const sim::Sample& v) { return closureResidual(x.claim, zero, v); });
      excess += estimate(s, [](const sim::Sample& v) { return v.ledger.Q_excess; });
      x.step_error_physics.push_back(physics);
      x.step_error_closure.push_back(closure);
      x.step_error_excess.push_back(excess);
    }
  }
  TrialChecks out;
  out.claim_source = entry.builtin ? "paper" : "user";
  for (const sim::Sample& s : samples) {
    const host::Ledger d = since(samples.front(), s);
    out.peak_energy = std::max({out.peak_energy, std::abs(s.kinetic_energy), std::abs(d.Pi),
                                std::abs(d.W_rot), std::abs(d.W_act), std::abs(d.W_c)});
  }
  out.blew_up = out.peak_energy > opt.blow_up_factor * opt.robot_energy;
  if (x.passivity() || x.lyapunov()) literalDeficit(x, out);
  // The stability analysis (stability claims only), whose verdict is check `gas`.
  if (x.lyapunov()) {
    GasOptions go;
    go.e_tol = opt.e_tol;
    go.u_tol = opt.u_tol;
    go.tracking = law.tracking;
    go.robot_energy = opt.robot_energy;
    go.W_rot_applies = x.claim.W_rot;
    out.gas = analyseGas(samples, go);
  }
  // Every check of the table, in its order (GAS and the expectation read the ones before),
  // then its row's gating policy.
  const std::vector<CheckInfo>& table = checkTable();
  for (std::size_t i = 0; i < table.size(); ++i) {
    CheckResult& r = out.at(static_cast<CheckId>(i));
    r = table[i].run(x, out);
    r.gating = gated(table[i].gating, x, literal_gates, gas_gates);
  }
  if (out.gas.ran) out.gas.gating = out.gas_verdict.gating;
  return out;
}

}  // namespace walker::verify
