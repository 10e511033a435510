#include <walker/apps/cli.hpp>

#include <charconv>
#include <iostream>

#include <walker/apps/plugins.hpp>
#include <walker/controller/law_table.hpp>
#include <walker/model/morphology.hpp>
#include <walker/verification/report/report.hpp>

namespace walker::cli {

std::uint64_t parseSeed(const char* option, const std::string& s) {
  std::uint64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(std::string(option) + " '" + s +
                                "': expected a whole number in [0, 18446744073709551615]");
  return v;
}

std::string lawList() {
  std::string s;
  for (const std::string& name : control::lawNames()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

int reportError() {
  try {
    throw;
  } catch (const model::MorphologyError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    const bool bad_input = dynamic_cast<const apps::PluginError*>(&e) != nullptr ||
                           dynamic_cast<const report::ReportError*>(&e) != nullptr ||
                           dynamic_cast<const std::invalid_argument*>(&e) != nullptr;
    std::cerr << "error: " << e.what() << "\n";
    return bad_input ? 2 : 1;
  }
}

}  // namespace walker::cli
