// A trial row's JSON line (trial_row.hpp): writing it (toJsonLine), its checksum, and the
// row's configuration (rowConfiguration).
#include <walker/verification/suite/trial_row.hpp>

#include <walker/controller/law_table.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/io/files.hpp>
#include <walker/verification/suite/suite.hpp>
#include <walker/verification/suite/trial_row_internal.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace walker::verify {

using Json = nlohmann::ordered_json;

namespace {

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json number(const std::optional<double>& v) { return v ? number(*v) : Json(nullptr); }

Json checkJson(const CheckResult& c) {
  Json j{{"pass", c.pass}, {"margin", c.margin},       {"worst", number(c.worst)},
         {"tol", number(c.tol)}, {"t_worst", number(c.t_worst)}, {"gating", c.gating}};
  // JSON has no infinity: a check that constrained nothing has margin +inf, written as a
  // large finite number so that "pass iff margin >= 0" still reads off the row.
  j["margin"] = std::isnan(c.margin) ? Json(nullptr)
                : std::isinf(c.margin) ? Json(c.margin > 0 ? 1e300 : -1e300)
                                       : Json(c.margin);
  if (!c.detail.empty()) j["detail"] = c.detail;
  return j;
}

Json gasJson(const GasResult& g) {
  return Json{{"converged", g.converged},         {"time", number(g.time)},
              {"at_rest", g.at_rest},             {"final_ke", number(g.final_ke)},
              {"final_vdot", number(g.final_vdot)}, {"e_inf_end", number(g.e_inf_end)},
              {"decay_rate", number(g.decay_rate)}, {"limit_cycle", g.limit_cycle},
              {"cycle_amplitude", number(g.cycle_amplitude)},
              {"cycle_frequency", number(g.cycle_frequency)},
              {"W_rot_rate", number(g.W_rot_rate)}, {"cause_kind", g.causeName()},
              {"cause", g.cause}};
}

/// A robustness: NaN as null, an infinity (a claim that constrained nothing) as ±1e300, as
/// a check's margin is written.
Json robustnessNumber(double v) {
  return std::isnan(v) ? Json(nullptr) : std::isinf(v) ? Json(v > 0 ? 1e300 : -1e300) : Json(v);
}

Json vec(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

}  // namespace

std::string checksum(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

const CheckResult* TrialRow::literalCheck() const {
  if (const auto* c = findCheck(CheckId::passivity_literal)) return c;
  return findCheck(CheckId::lyapunov_literal);
}

const CheckResult* TrialRow::accountedCheck() const {
  if (const auto* c = findCheck(CheckId::passivity_accounted)) return c;
  return findCheck(CheckId::lyapunov_accounted);
}

Json rowConfiguration(const TrialRow& r) {
  return Json{{"law", r.law},
         {"mode", enumToString(r.mode)},
         {"pss", enumToString(r.pss)},
         {"eps", number(r.eps)},
         {"rate_hz", number(r.rate_hz)},
         {"integrator", enumToString(r.integrator)},
         {"accuracy", number(r.accuracy)},
         {"tier", enumToString(r.tier)},
         {"gaf", enumToString(r.gaf)},
         {"torque_scale", number(r.torque_scale)},
         {"mechanics", r.mechanics},
         {"start", r.start},
         {"kp", number(r.kp)},
         {"kd", number(r.kd)},
         {"gains", r.gains},
         {"stiffness_scale", number(r.stiffness_scale)},
         {"transition_velocity", number(r.transition_velocity)},
         {"variant", r.variant},
         {"experiment", r.experiment},
         {"family", r.family}};
}

std::string toJsonLine(const TrialRow& r) {
  Json j{{"job", r.job},
         {"jobs_total", r.jobs_total},
         {"suite", r.suite},
         {"master_seed", std::to_string(r.master_seed)},
         {"version", r.version},
         {"plan", r.plan},
         {"study", enumToString(r.study)}};
  j.update(rowConfiguration(r));
  if (!r.law_origin.empty()) j["law_origin"] = r.law_origin;
  j["trial"] = r.trial;
  j["seed"] = std::to_string(r.seed);
  j["initial"] = Json{{"q", vec(r.initial.q)},
                      {"u", vec(r.initial.u)},
                      {"base_rpy", vec({r.initial.base_rpy[0], r.initial.base_rpy[1],
                                        r.initial.base_rpy[2]})},
                      {"lift", number(r.initial.lift)}};
  j["finding"] = r.finding;
  j["expect"] = r.expect;
  if (r.study == Study::experiment) {
    j["isolates"] = r.isolates;
    j["if_holds"] = r.if_holds;
    j["if_fails"] = r.if_fails;
  }
  j["start_residual"] = number(r.start_residual);
  j["start_feet_loaded"] = r.start_feet_loaded;
  if (r.linear.ran)
    j["linear"] = Json{{"equilibrium", r.linear.equilibrium}, {"growth", number(r.linear.growth)},
                       {"frequency_hz", number(r.linear.frequency_hz)}, {"mode", r.linear.mode},
                       {"verdict", r.linear.verdict}};
  j["status"] = r.ok ? "ok" : "error";
  if (!r.ok) j["error"] = r.error;
  j["t_end"] = number(r.t_end);
  j["steps"] = r.steps;
  j["integrator_messages"] = r.integrator_messages;
  j["gating_passed"] = r.gating_passed;
  if (!r.checks.empty()) {
    Json checks = Json::object();
    // Report order: the check table's.
    for (CheckId id : r.checks.ids()) checks[checkInfo(id).name] = checkJson(*r.findCheck(id));
    j["checks"] = checks;
    if (r.gas.ran) j["gas"] = gasJson(r.gas);
    j["literal_deficit"] = number(r.literal_deficit);
    j["settle"] = number(r.settle);
    j["literal_deficit_settled"] = number(r.literal_deficit_settled);
    j["blew_up"] = r.blew_up;
    j["peak_energy"] = number(r.peak_energy);
    j["robot_energy"] = number(r.robot_energy);
    j["peak_tau_pss"] = number(r.peak_tau_pss);
    if (r.study == Study::falsify) {
      const FalsifyRecord& x = r.falsify;
      j["falsify"] = Json{{"budget", x.budget},
                          {"search_worst", robustnessNumber(x.search_worst)},
                          {"random_worst", robustnessNumber(x.random_worst)},
                          {"search_worst_at", x.search_worst_at},
                          {"random_worst_at", x.random_worst_at},
                          {"search_first_violation", x.search_first_violation},
                          {"random_first_violation", x.random_first_violation},
                          {"search_gating_failures", x.search_gating_failures},
                          {"random_gating_failures", x.random_gating_failures},
                          {"q", vec(x.q)},
                          {"u", vec(x.u)}};
    }
    j["robustness"] = Json{{"literal", robustnessNumber(r.robustness.literal)},
                           {"accounted", robustnessNumber(r.robustness.accounted)},
                           {"gas", robustnessNumber(r.robustness.gas)}};
    const Explain& x = r.explain;
    j["explain"] = Json{{"Pi", number(x.Pi)},           {"Pi_flight", number(x.Pi_flight)},
                        {"Pi_partial", number(x.Pi_partial)},
                        {"Pi_budget", number(x.Pi_budget)}, {"Pi_eps", number(x.Pi_eps)},
                        {"Pi_hold", number(x.Pi_hold)},   {"W_rot", number(x.W_rot)},
                        {"U_plus", number(x.U_plus)},     {"flight", x.flight},
                        {"fell", x.fell}};
    const FinalState& f = r.final;
    j["final"] = Json{{"e_inf", number(f.e_inf)},
                      {"u_norm", number(f.u_norm)},
                      {"V0", number(f.V0)},
                      {"VT", number(f.VT)},
                      {"V_ratio", number(f.V_ratio)},
                      {"convergence_time", number(f.convergence_time)},
                      {"trunk_height", number(f.trunk_height)}};
    Json l = Json::object();
    for (const host::LedgerTerm& t : host::kLedgerTerms) l[t.name] = number(r.ledger.*t.member);
    j["ledger"] = l;
  }
  std::string text = j.dump();
  text.pop_back();  // the closing brace: the checksum covers everything before it
  const std::string sum = checksum(text + "}");
  return text + detail::kChecksumKey + sum + "\"}";
}

}  // namespace walker::verify
