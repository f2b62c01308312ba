#include "wavanim/bake/unit_guess.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

double RestPoseExtent(const Skeleton& skeleton) {
  std::vector<TransformT<double>> local(skeleton.joints.size());
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints[j];
    local[j].translation = glm::dvec3(joint.rest.translation);
    local[j].rotation = glm::dquat(joint.rest.rotation);
    local[j].scale = glm::dvec3(joint.rest.scale);
  }
  std::vector<glm::dmat4> model(skeleton.joints.size());
  LocalToModel<double>(skeleton, local, model);
  glm::dvec3 lo(1e300), hi(-1e300);
  auto add = [&](const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  for (const auto& m : model) add(Position(m));
  for (const EndSite& site : skeleton.end_sites) add(glm::dvec3(model[site.parent] * glm::dvec4(glm::dvec3(site.offset), 1.0)));
  if (model.empty()) return 0.0;
  const glm::dvec3 size = hi - lo;
  return std::max(size.x, std::max(size.y, size.z));
}

UnitGuess GuessUnitFromRestPose(const Skeleton& skeleton) {
  struct Candidate {
    double metres;
    const char* name;
  };
  static const Candidate kCandidates[] = {
      {0.01, "cm"}, {0.0254 / 0.45, "asf-unit"}, {1.0, "m"}, {0.0254, "in"}, {0.001, "mm"}};
  const double extent = RestPoseExtent(skeleton);
  const Candidate* best = &kCandidates[0];
  double best_score = 1e300;
  bool in_range = false;
  for (const Candidate& c : kCandidates) {
    const double h = extent * c.metres;
    if (h >= 1.4 && h <= 2.0) {
      best = &c;
      in_range = true;
      break;
    }
    const double score = h > 0 ? std::abs(std::log(h / 1.7)) : 1e300;
    if (score < best_score) {
      best_score = score;
      best = &c;
    }
  }
  char reason[200];
  std::snprintf(reason, sizeof reason, "guessed: rest-pose extent %.4g file units = %.3g m in %s%s", extent,
                extent * best->metres, best->name, in_range ? " (1.4-2.0 m)" : " (closest to 1.7 m; pass --unit)");
  return {best->metres, best->name, reason};
}

}  // namespace wavanim
