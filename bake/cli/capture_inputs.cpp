#include "capture_inputs.h"

#include <cmath>

namespace wavanim::cli {

const std::set<std::string> kTrackerOptionNames = {"iterations", "threshold", "max-distance", "model-points", "body-points", "subtree", "symmetric", "objective"};

const char* kTrackerOptionsHelp =
    "tracker options (docs/capture.md#tracking):\n"
    "  --iterations N      ICP iterations per link, at most (4)\n"
    "  --threshold E       link error above which the global check re-fits a link (0.7)\n"
    "  --max-distance CM   correspondences farther than this are ignored (10)\n"
    "  --model-points N    model points a link's ICP uses, at most (150)\n"
    "  --body-points N     model points of the whole-body rigid start (300; 0 = off)\n"
    "  --subtree 0|1       a link's ICP also fits the links below it (1)\n"
    "  --symmetric 0|1     correspondences from the cloud to the model too (1)\n"
    "  --objective plane|point  ICP distances along the cloud's normals, or point to point as the paper (plane)\n";

capture::TrackerOptions TrackerOptionsFrom(const Arguments& args) {
  capture::TrackerOptions o;
  auto integer = [&](const char* name, int fallback, int low, int high) {
    const double v = args.number(name, fallback);
    if (!(v >= low && v <= high) || v != std::floor(v))
      throw UsageError(std::string("--") + name + " must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    return static_cast<int>(v);
  };
  o.iterations = integer("iterations", o.iterations, 1, 1000);
  o.model_points_per_link = integer("model-points", o.model_points_per_link, 3, 1'000'000);
  o.body_points = integer("body-points", o.body_points, 0, 1'000'000);
  o.fit_subtree = integer("subtree", o.fit_subtree ? 1 : 0, 0, 1) == 1;
  o.symmetric = integer("symmetric", o.symmetric ? 1 : 0, 0, 1) == 1;
  if (const auto v = args.value("objective")) {
    if (*v == "plane") o.objective = capture::IcpObjective::kPointToPlane;
    else if (*v == "point") o.objective = capture::IcpObjective::kPointToPoint;
    else throw UsageError("--objective must be plane or point");
  }
  o.global_threshold = args.number("threshold", o.global_threshold);
  if (!(o.global_threshold > 0 && std::isfinite(o.global_threshold))) throw UsageError("--threshold must be positive");
  const double cm = args.number("max-distance", 100.0 * o.max_distance);
  if (!(cm > 0 && cm <= 1000)) throw UsageError("--max-distance must be in (0, 1000] cm");
  o.max_distance = cm / 100.0;
  return o;
}

}  // namespace wavanim::cli
