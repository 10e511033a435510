#include <walker/verification/suite/plan.hpp>

#include <algorithm>
#include <map>
#include <sstream>

#include <walker/io/files.hpp>

namespace walker::verify {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

/// A value of an entry as a message shows it: strings bare, anything else as JSON.
std::string shown(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

/// An option's value as a message shows it ("the suite's" when not given).
std::string optionText(const Json& options, const char* key) {
  if (!options.contains(key)) return "(not recorded)";
  const Json& v = options.at(key);
  if (std::string(key) == "laws") {
    if (!v.is_array() || v.empty()) return "(the suite's)";
    std::string s;
    for (const Json& x : v) s += (s.empty() ? "" : ",") + shown(x);
    return s;
  }
  if (std::string(key) == "convergence")
    return v.is_boolean() && !v.get<bool>() ? "off (--no-convergence)" : "on";
  if (v.is_null() || (v.is_string() && v.get<std::string>().empty()) ||
      (v.is_number_integer() && v.get<long>() < 0))
    return "(the suite's)";
  return shown(v);
}

constexpr const char* kOptionKeys[] = {"suite", "laws",        "morphology", "trials",
                                       "seed",  "convergence", "controller"};

std::string optionFlag(const std::string& key) {
  return key == "convergence" ? "--no-convergence" : "--" + key;
}

bool isHex16(const std::string& s) {
  return s.size() == 16 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

}  // namespace

std::string Plan::computeDigest() const {
  std::string text = suite + "\n" + std::to_string(master_seed) + "\n" + morphology_digest + "\n";
  for (const Json& j : jobs) text += j.dump() + "\n";
  return checksum(text);
}

Json planEntry(const TrialRow& r) {
  Json j{{"job", r.job}, {"study", enumToString(r.study)}};
  j.update(rowConfiguration(r));
  j["trial"] = r.trial;
  j["seed"] = std::to_string(r.seed);
  return j;
}

std::string planMismatch(const TrialRow& row, const Plan& plan) {
  const long n = static_cast<long>(plan.jobs.size());
  if (row.job < 0 || row.job >= n)
    return "job " + std::to_string(row.job) + ", but the plan has " + std::to_string(n) +
           " jobs (0.." + std::to_string(n - 1) + ")";
  if (row.jobs_total != n)
    return "jobs_total " + std::to_string(row.jobs_total) + ", but the plan has " +
           std::to_string(n) + " jobs";
  if (row.suite != plan.suite) return "suite " + row.suite + ", but the plan's is " + plan.suite;
  if (row.master_seed != plan.master_seed)
    return "master seed " + std::to_string(row.master_seed) + ", but the plan's is " +
           std::to_string(plan.master_seed);
  if (plan.shards > 1 && row.job % plan.shards != plan.shard)
    return "job " + std::to_string(row.job) + ", but shard " + std::to_string(plan.shard) + "/" +
           std::to_string(plan.shards) + " runs the jobs k with k mod " +
           std::to_string(plan.shards) + " = " + std::to_string(plan.shard);
  const Json entry = planEntry(row);
  const Json& want = plan.jobs[static_cast<std::size_t>(row.job)];
  for (const auto& [key, value] : want.items()) {
    const Json got = entry.contains(key) ? entry.at(key) : Json(nullptr);
    if (got != value)
      return key + " " + shown(got) + ", but the plan's job " + std::to_string(row.job) + " is " +
             key + " " + shown(value);
  }
  for (const auto& [key, value] : entry.items())
    if (!want.contains(key))
      return key + " " + shown(value) + ", but the plan's job " + std::to_string(row.job) +
             " has no " + key;
  if (row.plan != plan.digest)
    return "plan " + row.plan + ", but the plan's digest is " + plan.digest +
           " (a row of another run)";
  return "";
}

std::string differingOption(const Plan& here, const Plan& other) {
  for (const char* key : kOptionKeys)
    if (optionText(here.options, key) != optionText(other.options, key)) return optionFlag(key);
  if (here.morphology_digest != other.morphology_digest) return "--morphology";
  return "";
}

std::string planDifference(const Plan& here, const Plan& other) {
  const std::string there = other.where.empty() ? "the other plan" : other.where;
  for (const char* key : kOptionKeys) {
    const std::string a = optionText(here.options, key), b = optionText(other.options, key);
    if (a != b) return optionFlag(key) + " " + a + " here, " + b + " in " + there;
  }
  if (here.morphology_digest != other.morphology_digest)
    return "--morphology " + here.morphology + ": a different robot (digest " +
           here.morphology_digest + " here, " + other.morphology + " with " +
           other.morphology_digest + " in " + there + ")";
  return "";
}

std::string planJson(const Plan& p) {
  Json head{{"plan", p.digest},
            {"suite", p.suite},
            {"master_seed", std::to_string(p.master_seed)},
            {"morphology", p.morphology},
            {"morphology_digest", p.morphology_digest},
            {"shard", p.shard},
            {"shards", p.shards},
            {"options", p.options}};
  std::string text = head.dump();
  text.pop_back();
  text += ",\"jobs\":[";
  for (std::size_t i = 0; i < p.jobs.size(); ++i) text += (i ? ",\n" : "\n") + p.jobs[i].dump();
  return text + "\n]}\n";
}

void writePlan(const Plan& plan, const fs::path& file) {
  io::AtomicFile out(file);
  out.stream() << planJson(plan);
  out.commit();
}

Plan readPlan(const fs::path& file) {
  const std::string where = file.string();
  std::string text;
  try {
    text = io::readRegularFile(where, kMaxRunFileBytes);
  } catch (const io::ReadError& e) {
    throw RowError(e.what());
  }
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throw RowError(where + ": malformed JSON: " + e.what());
  }
  auto fail = [&](const std::string& key, const std::string& expected) -> RowError {
    return RowError(where + ": key \"" + key + "\": expected " + expected + ", found " +
                    (j.is_object() && j.contains(key) ? j.at(key).dump().substr(0, 40)
                                                      : std::string("nothing")));
  };
  if (!j.is_object()) throw RowError(where + ": expected a JSON object");
  Plan p;
  p.where = where;
  auto str = [&](const char* key) {
    if (!j.contains(key) || !j.at(key).is_string()) throw fail(key, "a string");
    return j.at(key).get<std::string>();
  };
  p.digest = str("plan");
  if (!isHex16(p.digest)) throw fail("plan", "16 hex digits");
  p.suite = str("suite");
  const std::string seed = str("master_seed");
  if (seed.empty() || seed.size() > 20 || !std::all_of(seed.begin(), seed.end(), ::isdigit))
    throw fail("master_seed", "a decimal string");
  try {
    p.master_seed = std::stoull(seed);
  } catch (const std::exception&) {
    throw fail("master_seed", "a 64-bit unsigned integer");
  }
  p.morphology = str("morphology");
  p.morphology_digest = str("morphology_digest");
  for (auto [key, field] : {std::pair{"shard", &p.shard}, std::pair{"shards", &p.shards}}) {
    if (!j.contains(key) || !j.at(key).is_number_integer()) throw fail(key, "an integer");
    const long v = j.at(key).get<long>();
    if (v < 0 || v > 1'000'000) throw fail(key, "an integer in 0..1000000");
    *field = static_cast<int>(v);
  }
  if (p.shards < 1 || p.shard >= p.shards) throw fail("shard", "i of i/K with 0 <= i < K");
  if (!j.contains("options") || !j.at("options").is_object()) throw fail("options", "an object");
  p.options = j.at("options");
  if (!j.contains("jobs") || !j.at("jobs").is_array()) throw fail("jobs", "an array");
  for (const Json& e : j.at("jobs")) {
    if (!e.is_object() || !e.contains("job") || !e.at("job").is_number_integer() ||
        e.at("job").get<long>() != static_cast<long>(p.jobs.size()))
      throw RowError(where + ": key \"jobs\": entry " + std::to_string(p.jobs.size()) +
                     " is not job " + std::to_string(p.jobs.size()) + "'s");
    p.jobs.push_back(e);
  }
  const std::string actual = p.computeDigest();
  if (actual != p.digest)
    throw RowError(where + ": plan digest " + p.digest + " does not match the plan's content (" +
                   actual + "): the file was edited or corrupted");
  return p;
}

void refuseDuplicateRows(const std::vector<TrialRow>& rows) {
  std::map<long, const TrialRow*> first;
  for (const TrialRow& r : rows) {
    const auto [it, inserted] = first.emplace(r.job, &r);
    if (!inserted)
      throw RowError("job " + std::to_string(r.job) + " twice: " + it->second->where + " and " +
                     r.where + " (each job must have exactly one row)");
  }
}

}  // namespace walker::verify
