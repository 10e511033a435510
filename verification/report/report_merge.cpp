// Merging rows into one run (report.hpp, "Merging"): the rows must come from one suite,
// master seed, jobs_total and (unless allowed) version; no job may appear twice, and
// mergeShards also refuses gaps.  Rows are sorted by job for every output.
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace walker::report {

namespace {

/// Throws if `value(row)` differs between rows, naming both values and rows.
void requireSame(const std::vector<TrialRow>& rows, const std::string& what,
                 const std::function<std::string(const TrialRow&)>& value) {
  if (rows.empty()) return;
  const std::string first = value(rows.front());
  for (const auto& r : rows) {
    const std::string v = value(r);
    if (v != first)
      throw ReportError("cannot combine rows of different runs: " + what + " " + first + " (" +
                        rows.front().where + ") but " + v + " (" + r.where + ")");
  }
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

/// The distinct values of `value(row)`, in row order.
std::vector<std::string> distinct(const std::vector<TrialRow>& rows,
                                  const std::function<std::string(const TrialRow&)>& value) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    std::string v = value(r);
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(std::move(v));
  }
  return out;
}

/// The two rows agree on everything but timing.
bool sameApartFromTiming(const TrialRow& a, const TrialRow& b) { return a.text == b.text; }

}  // namespace

std::vector<std::string> checkSameRun(const std::vector<TrialRow>& rows,
                                      const MergeOptions& options) {
  requireSame(rows, "suite", [](const TrialRow& r) { return quoted(r.suite); });
  requireSame(rows, "master seed", [](const TrialRow& r) { return std::to_string(r.master_seed); });
  requireSame(rows, "jobs_total", [](const TrialRow& r) { return std::to_string(r.jobs_total); });
  std::vector<std::string> warnings;
  const auto versions = distinct(rows, [](const TrialRow& r) { return r.version; });
  if (versions.size() > 1) {
    std::string list;
    for (const auto& v : versions) {
      const auto it =
          std::find_if(rows.begin(), rows.end(), [&](const TrialRow& r) { return r.version == v; });
      list += (list.empty() ? "" : ", ") + quoted(v) + " (" + it->where + ")";
    }
    if (!options.allow_version_mismatch)
      throw ReportError("the rows were produced by different versions of the code: " + list +
                        ". Rerun the shards from one build, or pass "
                        "--allow-version-mismatch to merge them anyway.");
    warnings.push_back("versions differ (merged with --allow-version-mismatch): " + list);
  }
  return warnings;
}

void checkNoDuplicateJobs(const std::vector<TrialRow>& rows) {
  std::map<long, const TrialRow*> first;
  std::vector<std::string> found;
  std::size_t count = 0;
  for (const auto& r : rows) {
    const auto [it, inserted] = first.emplace(r.job, &r);
    if (inserted) continue;
    ++count;
    if (found.size() < 5)
      found.push_back("job " + std::to_string(r.job) + " in " + it->second->where + " and " +
                      r.where +
                      (sameApartFromTiming(*it->second, r) ? " (the rows agree apart from timing)"
                                                           : " (and the rows differ)"));
  }
  if (count == 0) return;
  std::string msg = std::to_string(count) + " duplicate job" + (count > 1 ? "s" : "") +
                    " (each job must come from exactly one shard): ";
  for (std::size_t i = 0; i < found.size(); ++i) msg += (i ? "; " : "") + found[i];
  if (count > found.size()) msg += "; ...";
  throw ReportError(msg);
}

std::vector<long> missingJobs(const std::vector<TrialRow>& rows) {
  if (rows.empty()) return {};
  std::vector<bool> seen(static_cast<std::size_t>(rows.front().jobs_total), false);
  for (const auto& r : rows)
    if (r.job >= 0 && r.job < static_cast<long>(seen.size())) seen[r.job] = true;
  std::vector<long> missing;
  for (std::size_t j = 0; j < seen.size(); ++j)
    if (!seen[j]) missing.push_back(static_cast<long>(j));
  return missing;
}

void checkNoMissingJobs(const std::vector<TrialRow>& rows) {
  const auto missing = missingJobs(rows);
  if (missing.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < missing.size() && i < 10; ++i)
    list += (i ? ", " : "") + std::to_string(missing[i]);
  if (missing.size() > 10) list += ", ...";
  throw ReportError(std::to_string(missing.size()) + " of " +
                    std::to_string(rows.front().jobs_total) + " jobs missing (job " + list +
                    "): a shard is missing or did not finish");
}

void sortByJob(std::vector<TrialRow>& rows) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const TrialRow& a, const TrialRow& b) { return a.job < b.job; });
}

}  // namespace walker::report
