#include <walker/apps/csv.hpp>

#include <walker/core/json_reader.hpp>
#include <walker/io/files.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace walker::apps {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// The largest CSV read [bytes]: 4 GiB, hours of simulated walking at 100 rows/s.
constexpr std::uintmax_t kMaxCsvBytes = std::uintmax_t(4) << 30;

/// A value as it may be quoted in a message: printable ASCII only, abbreviated.
std::string printable(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 60)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return "\"" + out + (s.size() > 60 ? "...\"" : "\"");
}

}  // namespace

Table readCsv(const std::string& path) {
  std::string content;
  try {
    content = io::readRegularFile(path, kMaxCsvBytes);
  } catch (const io::ReadError& e) {
    throw CsvError(path + ": cannot read the file: " + e.why());
  }
  std::istringstream in(std::move(content));
  Table t;
  std::string line;
  if (!std::getline(in, line) || trim(line).empty())
    throw CsvError(path + ": empty file (expected a header line of column names, README.md)");
  t.names = split(line);
  for (std::size_t i = 0; i < t.names.size(); ++i) {
    if (t.names[i].empty())
      throw CsvError(path + ": line 1: column " + std::to_string(i + 1) + " has no name");
    // Column names become plot titles and labels: only safe names (the names a
    // morphology may give, with their prefixes) get anywhere near a gnuplot script.
    if (!isSafeName(t.names[i]))
      throw CsvError(path + ": line 1: column " + std::to_string(i + 1) + " name " +
                     printable(t.names[i]) + ": expected a name of " + kSafeNameRule);
    if (!t.index.emplace(t.names[i], i).second)
      throw CsvError(path + ": line 1: column name \"" + t.names[i] + "\" appears twice");
  }
  t.cols.assign(t.names.size(), {});
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != t.names.size())
      throw CsvError(path + ": line " + std::to_string(line_no) + ": " +
                     std::to_string(f.size()) + " fields, the header has " +
                     std::to_string(t.names.size()));
    for (std::size_t i = 0; i < f.size(); ++i) {
      const char* s = f[i].c_str();
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(s, &end);
      // The whole field must be the number: a NUL inside it ("1\0 2") is not its end.
      if (f[i].empty() || end != s + f[i].size())
        throw CsvError(path + ": line " + std::to_string(line_no) + ", column " +
                       t.names[i] + ": " + printable(f[i]) + " is not a number");
      t.cols[i].push_back(x);
    }
  }
  if (t.rows() == 0) throw CsvError(path + ": no data rows after the header");
  return t;
}

std::vector<std::string> missingColumns(const Table& t, const std::vector<std::string>& wanted) {
  std::vector<std::string> missing;
  for (const std::string& c : wanted)
    if (!t.has(c) && std::find(missing.begin(), missing.end(), c) == missing.end())
      missing.push_back(c);
  return missing;
}

}  // namespace walker::apps
