// The least-squares slope of a line through points: the decay rates the GAS check
// (verification/checks/gas.cpp) and the stability study (suite/stability_study.cpp) fit.
#pragma once

#include <cstddef>
#include <vector>

#include <walker/core/constants.hpp>

namespace walker {

/// The least-squares slope of y against x; NaN when the x do not spread (fewer than two
/// distinct values).
inline double leastSquaresSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : kNaN;
}

}  // namespace walker
