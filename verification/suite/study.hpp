// Which study of a suite a job and its trial row belong to (docs/theory.md section 5): the
// main families, the ε and rate convergence studies, an experiment, a stability map, a
// falsification search.  Its names are the rows' and the seeds' streams' ("main/stance").
#pragma once

#include <walker/core/enum_names.hpp>

namespace walker::verify {

enum class Study { main, eps, rate, experiment, map, falsify };
constexpr EnumNames<Study, 6> enumNames(Study) {
  return {"study",
          {{{Study::main, "main"},
            {Study::eps, "eps"},
            {Study::rate, "rate"},
            {Study::experiment, "experiment"},
            {Study::map, "map"},
            {Study::falsify, "falsify"}}}};
}
inline const char* toString(Study s) { return enumToString(s); }

}  // namespace walker::verify
