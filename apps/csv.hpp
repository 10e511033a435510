// Reading a trajectory CSV of `walker simulate --out` (columns:
// verification/simulation/csv_schema.hpp, README.md) into columns of numbers, for the figures
// (apps/plot.hpp) and the animation (apps/animate.hpp).
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker::apps {

/// A malformed or unreadable CSV; the message names the file, and the line and column.
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The columns of a CSV with a header line of unique names and numeric fields.
struct Table {
  std::vector<std::string> names;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<double>> cols;

  bool has(const std::string& c) const { return index.count(c) != 0; }
  /// Column c (its name from verification/simulation/csv_schema.hpp); throws CsvError naming
  /// c when the table has none (the readers check with missingColumns first).
  const std::vector<double>& col(const std::string& c) const {
    const auto it = index.find(c);
    if (it == index.end()) throw CsvError("no column \"" + c + "\" in the CSV (columns: README.md)");
    return cols[it->second];
  }
  std::size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
};

/// Reads `path`; throws CsvError for an unreadable file, an empty or duplicate column
/// name, a row with the wrong field count, a field that is not a number, or no rows.
Table readCsv(const std::string& path);

/// The names in `wanted` that `t` lacks, in order, each once.
std::vector<std::string> missingColumns(const Table& t, const std::vector<std::string>& wanted);

}  // namespace walker::apps
