// One problem found while loading a JSON file (a morphology, a robot, a controller file, a
// suite): the record every loader reports and core/json_reader.hpp collects.
#pragma once

#include <string>

namespace walker {

struct JsonIssue {
  std::string path;      ///< JSON pointer-like path, e.g. "/legs/2/femur/mass"
  std::string value;     ///< the value found, as JSON text ("<missing>" if absent)
  std::string expected;  ///< what was expected
  std::string str() const;
};

}  // namespace walker
