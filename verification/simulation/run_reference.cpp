#include <walker/verification/simulation/run_reference.hpp>

#include <walker/model/gait_geometry.hpp>

namespace walker::verify {

// Every robot a model file or a URDF may describe fits a Blend's stack buffer.
static_assert(model::limits::kMaxJoints <= control::Blend::kMaxJoints,
              "control::Blend::kMaxJoints is below the model's joint limit");

std::shared_ptr<const control::Reference> referenceFor(const model::Morphology& m,
                                                       const std::optional<Gait>& gait,
                                                       const control::GaitParams& params) {
  if (gait == Gait::crawl)
    return std::make_shared<control::CrawlGait>(model::gaitGeometry(m), params);
  return std::make_shared<control::SetPoint>(
      Eigen::Map<const Eigen::VectorXd>(m.posture.data(), m.jointCount()));
}

std::shared_ptr<const control::Reference> runReference(const model::Morphology& m,
                                                       const ReferenceSpec& spec) {
  auto ref = referenceFor(m, spec.gait, spec.gait_params);
  if (!spec.reconfigure) return ref;
  const model::Morphology target = model::loadMorphology(spec.reconfigure->to);
  model::requireSameRobot(*spec.reconfigure, m, target);
  return std::make_shared<control::Blend>(ref, referenceFor(target, spec.gait, spec.gait_params),
                                          spec.reconfigure->t0, spec.blend_duration);
}

}  // namespace walker::verify
