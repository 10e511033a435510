// Reading trial rows back (trial_row.hpp): one line (parseRow: its checksum, every key,
// and the row written back again must be the line as read) and a file of them (readTrials).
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
namespace fs = std::filesystem;

using detail::kChecksumKey;

namespace {

constexpr std::size_t kMaxLine = 1 << 20;  ///< a row is a few kB; refuse anything absurd
constexpr int kMaxDepth = 16;              ///< rows nest 3 levels deep

/// Short text of a JSON value for error messages.
std::string shortDump(const Json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

/// Reads keys of one JSON object; every error names the row ("FILE:LINE"), the key path
/// and what was expected.
class Fields {
 public:
  Fields(const Json& obj, std::string where, std::string path = "")
      : obj_(obj), where_(std::move(where)), path_(std::move(path)) {}

  bool present(const char* key) const { return obj_.contains(key); }
  const Json& at(const char* key) const {
    if (!present(key)) throw RowError(where_ + ": missing key \"" + name(key) + "\"");
    return obj_.at(key);
  }
  std::string str(const char* key) const {
    const Json& v = at(key);
    if (!v.is_string()) fail(key, "a string", v);
    return v.get<std::string>();
  }
  /// A number; JSON null (how NaN and infinities are written) reads as NaN.
  double num(const char* key) const {
    const Json& v = at(key);
    if (v.is_null()) return kNaN;
    if (!v.is_number()) fail(key, "a number", v);
    return v.get<double>();
  }
  std::optional<double> optNum(const char* key) const {
    if (!present(key) || at(key).is_null()) return std::nullopt;
    return num(key);
  }
  long integer(const char* key, long lo, long hi) const {
    const Json& v = at(key);
    if (!v.is_number_integer()) fail(key, "an integer", v);
    const long x = v.get<long>();
    if (x < lo || x > hi)
      fail(key, "an integer in " + std::to_string(lo) + ".." + std::to_string(hi), v);
    return x;
  }
  /// A 64-bit unsigned integer written as a decimal string.
  std::uint64_t seed(const char* key) const {
    const Json& v = at(key);
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (!s.empty() && s.size() <= 20 && std::all_of(s.begin(), s.end(), ::isdigit)) {
        try {
          return std::stoull(s);
        } catch (const std::exception&) {
        }
      }
    }
    fail(key, "a decimal string of a 64-bit unsigned integer", v);
  }
  bool boolean(const char* key) const {
    const Json& v = at(key);
    if (!v.is_boolean()) fail(key, "true or false", v);
    return v.get<bool>();
  }
  Fields object(const char* key) const {
    const Json& v = at(key);
    if (!v.is_object()) fail(key, "an object", v);
    return Fields(v, where_, name(key));
  }
  std::vector<double> numbers(const char* key, std::size_t max_size) const {
    const Json& v = at(key);
    if (!v.is_array() || v.size() > max_size)
      fail(key, "an array of at most " + std::to_string(max_size) + " numbers", v);
    std::vector<double> out;
    for (const Json& x : v) {
      if (!x.is_null() && !x.is_number()) fail(key, "an array of numbers", v);
      out.push_back(x.is_null() ? kNaN : x.get<double>());
    }
    return out;
  }
  /// One of `allowed`, else an error listing them.
  std::string oneOf(const char* key, const std::vector<std::string>& allowed) const {
    std::string v = str(key);
    if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return v;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
    fail(key, "one of " + list, Json(v));
  }
  /// One of the names of enum E (its enumNames table).
  template <typename E>
  E enumOf(const char* key) const {
    return enumParse<E>(oneOf(key, enumNameList<E>()));
  }
  const Json& json() const { return obj_; }
  const std::string& where() const { return where_; }
  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void fail(const std::string& key, const std::string& expected,
                         const Json& found) const {
    throw RowError(where_ + ": key \"" + name(key) + "\": expected " + expected + ", found " +
                   found.type_name() + " " + shortDump(found));
  }

 private:
  const Json& obj_;
  std::string where_;
  std::string path_;
};

/// The names a value read from a row may take: they reach file names, plot scripts and
/// report tables, so nothing else is accepted.
std::vector<std::string> lawNames() { return control::lawNames(); }  // built in and registered

/// A safe name (core/safe_name.hpp).
std::string safeName(const Fields& in, const char* key) {
  const std::string v = in.str(key);
  if (!isSafeName(v)) in.fail(key, std::string("a name of ") + kSafeNameRule, Json(v));
  return v;
}

CheckResult readCheck(const Fields& c) {
  CheckResult k;
  k.ran = true;
  k.pass = c.boolean("pass");
  k.margin = c.num("margin");
  k.gating = c.boolean("gating");
  k.worst = c.num("worst");
  k.tol = c.num("tol");
  k.t_worst = c.num("t_worst");
  if (c.present("detail")) k.detail = c.str("detail");
  // The runner's contract: pass iff margin >= 0.  A row that breaks it is a runner bug.
  if (!std::isnan(k.margin) && (k.margin >= 0) != k.pass)
    throw RowError(c.where() + ": key \"" + c.name("pass") + "\" is " +
                   (k.pass ? "true" : "false") + " but margin is " + shortDump(Json(k.margin)) +
                   " (pass iff margin >= 0)");
  return k;
}

GasResult readGas(const Fields& g) {
  GasResult r;
  r.ran = true;
  r.converged = g.boolean("converged");
  r.time = g.num("time");
  r.at_rest = g.boolean("at_rest");
  r.final_ke = g.num("final_ke");
  r.final_vdot = g.num("final_vdot");
  r.e_inf_end = g.num("e_inf_end");
  r.decay_rate = g.num("decay_rate");
  r.limit_cycle = g.boolean("limit_cycle");
  r.cycle_amplitude = g.num("cycle_amplitude");
  r.cycle_frequency = g.num("cycle_frequency");
  r.W_rot_rate = g.num("W_rot_rate");
  r.cause_kind = enumParse<GasCause>(g.oneOf("cause_kind", enumNameList<GasCause>()));
  r.cause = g.str("cause");
  return r;
}

void readIdentity(const Fields& in, TrialRow& r) {
  r.jobs_total = in.integer("jobs_total", 1, 10'000'000);
  r.job = in.integer("job", 0, r.jobs_total - 1);
  r.suite = safeName(in, "suite");
  r.master_seed = in.seed("master_seed");
  r.version = in.str("version");
  if (r.version.size() > 200) in.fail("version", "at most 200 characters", Json(r.version));
  r.plan = in.str("plan");
  if (r.plan.size() != 16 || !std::all_of(r.plan.begin(), r.plan.end(), [](char c) {
        return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
      }))
    in.fail("plan", "16 lowercase hex digits (the plan's digest)", Json(r.plan));
  r.study = in.enumOf<Study>("study");
  r.law = in.str("law");
  r.law_origin = in.present("law_origin") ? in.str("law_origin") : "";
  if (r.law_origin.size() > 4096) in.fail("law_origin", "at most 4096 characters", Json(r.law_origin));
  {
    const std::vector<std::string> known = lawNames();
    if (std::find(known.begin(), known.end(), r.law) == known.end())
      in.fail("law",
              r.law_origin.empty()
                  ? "a built-in law or one registered in this program"
                  : "a law registered in this program (the row's law is " + r.law_origin +
                        ": load it with walker --plugin PATH.so)",
              Json(r.law));
  }
  r.mode = in.enumOf<host::Mode>("mode");
  r.pss = in.enumOf<control::PssForm>("pss");
  r.eps = in.num("eps");
  r.rate_hz = in.optNum("rate_hz");
  if (r.study == Study::rate && !r.rate_hz)
    throw RowError(in.where() + ": a \"rate\" study row needs a rate_hz (found none)");
  r.integrator = in.enumOf<sim::IntegratorKind>("integrator");
  r.accuracy = in.num("accuracy");
  r.tier = in.enumOf<Tier>("tier");
  r.gaf = in.enumOf<control::GafSource>("gaf");
  r.torque_scale = in.num("torque_scale");
  r.mechanics = in.oneOf("mechanics", enumNameList<model::Mechanics>());
  r.start = in.oneOf("start", enumNameList<Start>());
  r.kp = in.num("kp");
  r.kd = in.num("kd");
  r.gains = in.str("gains");
  if (r.gains.size() > 20000) in.fail("gains", "at most 20000 characters", Json(r.gains));
  r.stiffness_scale = in.num("stiffness_scale");
  r.transition_velocity = in.num("transition_velocity");
  r.variant = in.oneOf("variant", enumNameList<Variant>());
  r.experiment = in.str("experiment");
  if (r.study == Study::experiment ? !isSafeName(r.experiment) : !r.experiment.empty())
    in.fail("experiment", r.study == Study::experiment ? "a safe name" : "\"\" outside an experiment",
            Json(r.experiment));
  r.family = safeName(in, "family");
  r.trial = in.integer("trial", 0, 10'000'000);
  r.seed = in.seed("seed");
  const Fields ini = in.object("initial");
  r.initial.q = ini.numbers("q", 10'000);
  r.initial.u = ini.numbers("u", 10'000);
  const std::vector<double> rpy = ini.numbers("base_rpy", 3);
  if (rpy.size() != 3) ini.fail("base_rpy", "3 numbers", ini.at("base_rpy"));
  std::copy(rpy.begin(), rpy.end(), r.initial.base_rpy);
  r.initial.lift = ini.num("lift");
  r.finding = in.oneOf("finding", enumNameList<Finding>());
  r.expect = in.oneOf("expect", enumNameList<Expectation>());
  if (r.study == Study::experiment) {
    for (auto [key, field] : {std::pair{"isolates", &TrialRow::isolates},
                              std::pair{"if_holds", &TrialRow::if_holds},
                              std::pair{"if_fails", &TrialRow::if_fails}}) {
      r.*field = in.str(key);
      if ((r.*field).size() > 2000) in.fail(key, "at most 2000 characters", Json(r.*field));
    }
  }
  r.start_residual = in.num("start_residual");
  r.start_feet_loaded = in.integer("start_feet_loaded", -1, 100000);
  if (in.present("linear")) {
    const Fields l = in.object("linear");
    r.linear.ran = true;
    r.linear.equilibrium = l.boolean("equilibrium");
    r.linear.growth = l.num("growth");
    r.linear.frequency_hz = l.num("frequency_hz");
    r.linear.mode = l.str("mode");
    if (!r.linear.mode.empty()) r.linear.mode = safeName(l, "mode");
    r.linear.verdict = l.oneOf("verdict", {"unstable", "stable", "stable up to neutral modes", ""});
  }
}

void readOutcome(const Fields& in, TrialRow& r) {
  r.ok = in.oneOf("status", {"ok", "error"}) == "ok";
  r.t_end = in.num("t_end");
  r.steps = in.integer("steps", 0, std::numeric_limits<long>::max());
  r.integrator_messages = in.integer("integrator_messages", 0, std::numeric_limits<long>::max());
  r.gating_passed = in.boolean("gating_passed");
  if (!r.ok) r.error = in.str("error");
  if (!in.present("checks")) return;  // an error before the first sample: nothing to read
  const Fields checks = in.object("checks");
  for (const auto& [name, value] : checks.json().items()) {
    const std::optional<CheckId> id = findCheckId(name);
    if (!id) {
      std::string known;
      for (const CheckInfo& c : checkTable()) known += (known.empty() ? "" : ", ") + c.name;
      throw RowError(in.where() + ": key \"" + checks.name(name) +
                     "\": no check of that name (the checks are " + known + ")");
    }
    if (!value.is_object()) checks.fail(name, "an object", value);
    r.checks[*id] = readCheck(Fields(value, in.where(), checks.name(name)));
  }
  if (in.present("gas")) r.gas = readGas(in.object("gas"));
  r.literal_deficit = in.num("literal_deficit");
  r.settle = in.num("settle");
  r.literal_deficit_settled = in.num("literal_deficit_settled");
  r.blew_up = in.boolean("blew_up");
  r.peak_energy = in.num("peak_energy");
  r.robot_energy = in.num("robot_energy");
  r.peak_tau_pss = in.num("peak_tau_pss");
  if (r.study == Study::falsify) {
    const Fields f = in.object("falsify");
    FalsifyRecord& x = r.falsify;
    x.ran = true;
    const long big = std::numeric_limits<long>::max();
    x.budget = f.integer("budget", 1, big);
    x.search_worst = f.num("search_worst");
    x.random_worst = f.num("random_worst");
    x.search_worst_at = f.integer("search_worst_at", -1, big);
    x.random_worst_at = f.integer("random_worst_at", -1, big);
    x.search_first_violation = f.integer("search_first_violation", -1, big);
    x.random_first_violation = f.integer("random_first_violation", -1, big);
    x.search_gating_failures = f.integer("search_gating_failures", 0, big);
    x.random_gating_failures = f.integer("random_gating_failures", 0, big);
    x.q = f.numbers("q", 10'000);
    x.u = f.numbers("u", 10'000);
  }
  const Fields rob = in.object("robustness");
  r.robustness.literal = rob.num("literal");
  r.robustness.accounted = rob.num("accounted");
  r.robustness.gas = rob.num("gas");
  const Fields e = in.object("explain");
  Explain& x = r.explain;
  x.Pi = e.num("Pi");
  x.Pi_flight = e.num("Pi_flight");
  x.Pi_partial = e.num("Pi_partial");
  x.Pi_budget = e.num("Pi_budget");
  x.Pi_eps = e.num("Pi_eps");
  x.Pi_hold = e.num("Pi_hold");
  x.W_rot = e.num("W_rot");
  x.U_plus = e.num("U_plus");
  x.flight = e.boolean("flight");
  x.fell = e.boolean("fell");
  const Fields f = in.object("final");
  r.final.e_inf = f.num("e_inf");
  r.final.u_norm = f.num("u_norm");
  r.final.V0 = f.num("V0");
  r.final.VT = f.num("VT");
  r.final.V_ratio = f.num("V_ratio");
  r.final.convergence_time = f.optNum("convergence_time");
  r.final.trunk_height = f.num("trunk_height");
  const Fields l = in.object("ledger");
  for (const host::LedgerTerm& t : host::kLedgerTerms) r.ledger.*t.member = l.num(t.name);
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// The first place where the row as read (`raw`) and the row as the runner would write it
/// back (`canon`) differ: a key the runner does not write there, or a value that does not
/// read back as written.  "" when they agree (key order aside).
std::string firstDifference(const Json& raw, const Json& canon, const std::string& path) {
  if (raw.is_object() && canon.is_object()) {
    for (const auto& [key, value] : raw.items()) {
      const std::string name = path.empty() ? key : path + "." + key;
      if (key == "checksum" && path.empty()) continue;
      if (!canon.contains(key))
        return "key \"" + name + "\" is not one the runner writes here (an unknown key, or one "
               "that does not belong to this row)";
      const std::string d = firstDifference(value, canon.at(key), name);
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : canon.items())
      if (!raw.contains(key) && !(key == "checksum" && path.empty()))
        return "missing key \"" + (path.empty() ? key : path + "." + key) + "\"";
    return "";
  }
  if (raw.is_array() && canon.is_array() && raw.size() == canon.size()) {
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const std::string d = firstDifference(raw[i], canon[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (raw == canon) return "";
  return "key \"" + path + "\": " + shortDump(raw) + " does not read back as written (" +
         shortDump(canon) + ")";
}

}  // namespace

TrialRow parseRow(const std::string& line, const std::string& where) {
  TrialRow r;
  r.where = where;
  r.text = trimmed(line);
  if (r.text.size() > kMaxLine)
    throw RowError(where + ": a line of " + std::to_string(r.text.size()) +
                   " bytes: a trial row is at most " + std::to_string(kMaxLine));
  // The checksum first: it covers the text exactly as written.
  const auto at = r.text.rfind(kChecksumKey);
  const std::size_t key_len = std::char_traits<char>::length(kChecksumKey);
  if (at == std::string::npos || r.text.size() != at + key_len + 16 + 2 ||
      r.text.compare(r.text.size() - 2, 2, "\"}") != 0)
    throw RowError(where + ": no \"checksum\" as the row's last key (not a row of this "
                           "version, or cut short)");
  const std::string written = r.text.substr(at + key_len, 16);
  const std::string actual = checksum(r.text.substr(0, at) + "}");
  if (written != actual)
    throw RowError(where + ": checksum " + written + " does not match the row's content (" +
                   actual + "): the row was edited or corrupted");
  Json raw;
  try {
    json::DuplicateKeys duplicates;
    raw = Json::parse(r.text, [&duplicates](int depth, Json::parse_event_t e, Json& parsed) {
      if (depth > kMaxDepth) throw RowError("nested deeper than " + std::to_string(kMaxDepth));
      duplicates.event(e, parsed);
      if (const auto& d = duplicates.first()) throw RowError(d->str());
      return true;
    });
  } catch (const RowError& e) {
    throw RowError(where + ": " + e.what());
  } catch (const Json::exception& e) {  // syntax errors, and numbers beyond a double
    throw RowError(where + ": malformed JSON: " + e.what());
  }
  if (!raw.is_object())
    throw RowError(where + ": expected a JSON object, found " + std::string(raw.type_name()));
  const Fields in(raw, where);
  readIdentity(in, r);
  readOutcome(in, r);
  // The row read back must be the row as written: nothing the reader skipped.
  std::string difference;
  try {
    difference = firstDifference(raw, Json::parse(toJsonLine(r)), "");
  } catch (const Json::exception& e) {
    difference = std::string("cannot be written back: ") + e.what();
  }
  if (!difference.empty()) throw RowError(where + ": " + difference);
  return r;
}

std::vector<TrialRow> readTrials(const fs::path& dir) {
  const fs::path file = dir / "trials.jsonl";
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec)))
    throw RowError(dir.string() + ": no trials.jsonl (is this a run directory?)");
  std::istringstream in;
  try {
    in.str(io::readRegularFile(file.string(), kMaxRunFileBytes));
  } catch (const io::ReadError& e) {
    throw RowError(e.what());
  }
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::vector<TrialRow> rows;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (trimmed(lines[i]).empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(i + 1);
    try {
      rows.push_back(parseRow(lines[i], where));
    } catch (const RowError& e) {
      const bool last = i + 1 == lines.size();
      throw RowError(std::string(e.what()) +
                        (last ? " (the last line: was the run interrupted while writing?)" : ""));
    }
  }
  // Timing lives beside the rows (rows of equal runs are byte-identical): read it if there.
  std::istringstream timing;
  if (fs::exists(fs::symlink_status(dir / "timing.jsonl", ec))) {
    try {
      timing.str(io::readRegularFile((dir / "timing.jsonl").string(), kMaxRunFileBytes));
    } catch (const io::ReadError& e) {
      throw RowError(e.what());
    }
  }
  std::map<long, double> wall;
  for (std::string line; std::getline(timing, line);) {
    long job = -1;
    double w = kNaN;
    if (std::sscanf(line.c_str(), "{\"job\":%ld,\"wall_seconds\":%lf}", &job, &w) == 2) wall[job] = w;
  }
  for (TrialRow& r : rows)
    if (wall.count(r.job)) r.wall_seconds = wall[r.job];
  return rows;
}

std::vector<TrialRow> readTrials(const std::vector<fs::path>& dirs) {
  std::vector<TrialRow> rows;
  for (const auto& dir : dirs) {
    auto part = readTrials(dir);
    rows.insert(rows.end(), std::make_move_iterator(part.begin()),
                std::make_move_iterator(part.end()));
  }
  return rows;
}

}  // namespace walker::verify
