// The ci suite cut to one stance trial of the given laws: the smallest suite that takes a
// law through the runner, the checks, the summary and JUnit (the suite-level tests of a
// law, a check, a plugin, a mutant).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <walker/verification/suite/suite.hpp>

namespace walker::test {

/// The ci suite named `name`, for `laws`, `duration` seconds per trial, with one trial of
/// its first family (stance) and no experiments, maps, convergence studies or falsification.
inline nlohmann::json tinySuite(const std::string& name, const std::vector<std::string>& laws,
                                double duration) {
  nlohmann::json j = nlohmann::json::parse(verify::loadSuiteText("ci"));
  j["name"] = name;
  j["laws"] = laws;
  j["run"]["duration"] = duration;
  nlohmann::json stance = j["families"][0];
  stance["trials"] = 1;
  stance.erase("laws");
  stance.erase("duration");
  j["families"] = nlohmann::json::array({stance});  // not {stance}: clang copies a one-element list
  j["convergence"]["laws"] = nlohmann::json::array();
  j.erase("experiments");
  j.erase("maps");
  j.erase("falsify");
  return j;
}

/// tinySuite written to `file`; returns its path.
inline std::string writeTinySuite(const std::filesystem::path& file, const std::string& name,
                                  const std::vector<std::string>& laws, double duration) {
  std::ofstream(file) << tinySuite(name, laws, duration).dump(2);
  return file.string();
}

}  // namespace walker::test
