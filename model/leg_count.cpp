// Morphology: generated walkers, a base's legs spread along its trunk (withLegCount).
#include <walker/model/morphology.hpp>

#include <walker/core/json_reader.hpp>
#include <walker/model/morphology_internal.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker::model {

using json::text;
using namespace detail;

Morphology withLegCount(const Morphology& base, int legs) {
  if (legs < 2 || legs % 2 != 0 || legs > limits::kMaxLegs)
    throw std::invalid_argument("withLegCount: legs = " + std::to_string(legs) +
                                ": expected an even number in [2, " +
                                std::to_string(limits::kMaxLegs) + "]");
  if (base.isRobot())
    throw std::invalid_argument("withLegCount: base " + text(base.name) +
                                " is a general robot; it needs a walker morphology");
  if (std::vector<MorphologyIssue> issues = validateMorphology(base); !issues.empty())
    throw MorphologyError("withLegCount base " + text(base.name), std::move(issues));
  const int pairs = legs / 2;

  // Segment origins in the middle frame at q = 0 (all segments share its orientation).
  std::array<Vec3, 3> origin{};
  for (std::size_t k = 0; k < 2; ++k) {
    const TrunkJoint& tj = base.walker().trunk_joints[k];
    Vec3& o = origin[k == 0 ? 0 : 2];
    for (int a = 0; a < 3; ++a) o[a] = tj.parent_point[a] - tj.child_point[a];
  }
  auto segmentIndex = [](const std::string& name) {
    return static_cast<std::size_t>(
        std::find(kSegmentNames.begin(), kSegmentNames.end(), name) - kSegmentNames.begin());
  };
  auto mountInMiddle = [&](const Leg& leg) {
    const Vec3& o = origin[segmentIndex(leg.segment)];
    return Vec3{leg.mount_position[0] + o[0], leg.mount_position[1] + o[1],
                leg.mount_position[2] + o[2]};
  };

  // The base's legs by side, with their x and standing angles.
  struct SideLeg {
    double x;
    std::array<double, 3> posture;
  };
  std::array<const Leg*, 2> templ{nullptr, nullptr};  // right, left
  std::array<std::vector<SideLeg>, 2> side;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (std::size_t i = 0; i < base.walker().legs.size(); ++i) {
    const Vec3 p = mountInMiddle(base.walker().legs[i]);
    x_lo = std::min(x_lo, p[0]);
    x_hi = std::max(x_hi, p[0]);
    if (p[1] == 0) continue;
    const int s = p[1] < 0 ? 0 : 1;
    if (!templ[s]) templ[s] = &base.walker().legs[i];
    side[s].push_back({p[0], {base.posture[3 * i], base.posture[3 * i + 1], base.posture[3 * i + 2]}});
  }
  for (int s = 0; s < 2; ++s) {
    if (!templ[s])
      throw std::invalid_argument("withLegCount: base " + text(base.name) + " has no " +
                                  (s == 0 ? "right leg (mount y < 0" : "left leg (mount y > 0") +
                                  " in the middle segment frame)");
    std::stable_sort(side[s].begin(), side[s].end(),
                     [](const SideLeg& a, const SideLeg& b) { return a.x < b.x; });
  }
  if (!(x_hi > x_lo)) x_lo = origin[0][0], x_hi = origin[2][0];

  // Piecewise-linear interpolation of a side's standing angles in x, clamped at the ends.
  auto postureAt = [](const std::vector<SideLeg>& legs_of_side, double x) {
    if (x <= legs_of_side.front().x) return legs_of_side.front().posture;
    if (x >= legs_of_side.back().x) return legs_of_side.back().posture;
    std::size_t i = 0;
    while (legs_of_side[i + 1].x < x) ++i;
    const SideLeg &a = legs_of_side[i], &b = legs_of_side[i + 1];
    if (!(b.x > a.x)) return a.posture;
    const double w = (x - a.x) / (b.x - a.x);
    std::array<double, 3> q;
    for (int k = 0; k < 3; ++k) q[k] = (1 - w) * a.posture[k] + w * b.posture[k];
    return q;
  };
  // The segment whose box (centred on its origin) contains x, else the nearest one.
  auto segmentAt = [&](double x) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < 3; ++k) {
      const double half = 0.5 * base.walker().segments[k].size[0];
      const double d = std::max(0.0, std::abs(x - origin[k][0]) - half);
      if (d < best_d) best = k, best_d = d;
    }
    return best;
  };
  auto stationName = [pairs](int k) -> std::string {
    if (pairs == 1) return "M";
    if (pairs == 2) return k == 0 ? "R" : "F";
    if (pairs == 3) return std::string(1, "RMF"[k]);
    return "P" + std::to_string(k + 1);
  };

  Morphology m = base;
  m.name = base.name + "-" + std::to_string(legs) + "legs";
  m.walker().legs.clear();
  std::vector<std::array<double, 3>> leg_posture;
  // Right legs rear to front, then left legs front to rear.
  for (int slot = 0; slot < legs; ++slot) {
    const int s = slot < pairs ? 0 : 1;
    const int k = s == 0 ? slot : legs - 1 - slot;  // station, 0 = rear
    const double x = pairs == 1 ? 0.5 * (x_lo + x_hi) : x_lo + (x_hi - x_lo) * k / (pairs - 1);
    Leg leg = *templ[s];
    leg.name = stationName(k) + (s == 0 ? "R" : "L");
    for (std::size_t j = 0; j < 3; ++j) leg.joints[j].name = legJointName(leg.name, j);
    const Vec3 p = mountInMiddle(*templ[s]);
    const std::size_t seg = segmentAt(x);
    leg.segment = kSegmentNames[seg];
    leg.mount_position = {x - origin[seg][0], p[1] - origin[seg][1], p[2] - origin[seg][2]};
    std::array<double, 3> q = postureAt(side[s], x);
    for (std::size_t j = 0; j < 3; ++j)
      q[j] = std::clamp(q[j], leg.joints[j].lower, leg.joints[j].upper);
    leg_posture.push_back(q);
    m.walker().legs.push_back(std::move(leg));
  }
  m.posture.clear();
  for (const auto& q : leg_posture) m.posture.insert(m.posture.end(), q.begin(), q.end());
  const std::size_t trunk0 = 3 * base.walker().legs.size();
  m.posture.insert(m.posture.end(), base.posture.begin() + trunk0, base.posture.end());

  std::ostringstream d;
  d << "Generated by withLegCount from " << text(base.name) << ": " << legs << " legs in "
    << pairs << " pairs spread along the trunk, copies of its first right and left legs; "
    << "total mass " << m.totalMass() << " kg (the base's " << base.totalMass()
    << " kg: nothing is rescaled). " << base.description;
  m.description = d.str();
  // Nothing is rescaled, so enough legs outweigh the base's feet (the penetration rule).
  if (std::vector<MorphologyIssue> issues = validateMorphology(m); !issues.empty())
    throw MorphologyError("withLegCount(" + text(base.name) + ", " + std::to_string(legs) + ")",
                          std::move(issues));
  return m;
}

}  // namespace walker::model
