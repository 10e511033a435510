// tests/data/minipup.urdf imported in its standing posture (legs nearly straight: hip roll
// ±0.19, hip pitch 0.15, knee -0.3 rad), the small imported quadruped several tests use.
#pragma once

#include <string>

#include <walker/model/morphology.hpp>
#include <walker/model/urdf_import.hpp>

namespace walker::test {

/// The posture as `model import-urdf --posture` takes it.
inline std::string minipupPosture() {
  std::string s;
  for (const char* leg : {"FL", "FR", "RL", "RR"})
    s += std::string(s.empty() ? "" : ",") + leg + "_hip_roll=" + (leg[1] == 'L' ? "-0.19" : "0.19") +
         "," + leg + "_hip_pitch=0.15," + leg + "_knee=-0.3";
  return s;
}

/// The imported model, with the walker's contact.
inline model::Morphology minipup() {
  model::UrdfImportOptions o;
  o.feet = {"FL_foot", "FR_foot", "RR_foot", "RL_foot"};
  o.contact = model::preset("arachnid").contact;
  for (const char* leg : {"FL", "FR", "RL", "RR"}) {
    o.posture.emplace_back(std::string(leg) + "_hip_roll", leg[1] == 'L' ? -0.19 : 0.19);
    o.posture.emplace_back(std::string(leg) + "_hip_pitch", 0.15);
    o.posture.emplace_back(std::string(leg) + "_knee", -0.3);
  }
  return model::importUrdfFile(std::string(WALKER_SOURCE_DIR) + "/tests/data/minipup.urdf", o)
      .model;
}

}  // namespace walker::test
