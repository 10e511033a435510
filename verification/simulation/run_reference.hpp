// The desired trajectory of a run on a morphology: its posture, or the crawl gait on it,
// and, for a run-time reconfiguration (model/reconfigure.hpp), the blend from FROM's
// reference into TO's.  `walker simulate` builds its reference here.
#pragma once

#include <memory>
#include <optional>

#include <walker/controller/gait.hpp>
#include <walker/controller/reference.hpp>
#include <walker/core/enum_names.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/reconfigure.hpp>

namespace walker::verify {

enum class Gait { crawl };
constexpr EnumNames<Gait, 1> enumNames(Gait) { return {"gait", {{{Gait::crawl, "crawl"}}}}; }

struct ReferenceSpec {
  std::optional<Gait> gait;  ///< empty: hold the posture
  control::GaitParams gait_params;
  std::optional<model::Reconfiguration> reconfigure;
  double blend_duration = 2.0;  ///< of the reconfiguration's blend [s]
};

/// The posture of `m` (a SetPoint), or the gait on it (model::gaitGeometry of `m`).
std::shared_ptr<const control::Reference> referenceFor(const model::Morphology& m,
                                                       const std::optional<Gait>& gait,
                                                       const control::GaitParams& params);

/// The run's reference on `m`: referenceFor(m), or with spec.reconfigure (m is then FROM)
/// the Blend from it into referenceFor(TO) over [t0, t0 + blend_duration].  Loads TO;
/// throws std::invalid_argument when TO is not the same robot (model::requireSameRobot).
std::shared_ptr<const control::Reference> runReference(const model::Morphology& m,
                                                       const ReferenceSpec& spec);

}  // namespace walker::verify
