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

int IntegerOption(const Arguments& args, const std::string& name, int fallback, int low, int high) {
  const double v = args.number(name, fallback);
  if (!(v >= low && v <= high) || v != std::floor(v))
    throw UsageError("--" + name + " must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  return static_cast<int>(v);
}

capture::TrackerOptions TrackerOptionsFrom(const Arguments& args) {
  capture::TrackerOptions o;
  auto integer = [&](const char* name, int fallback, int low, int high) { return IntegerOption(args, name, fallback, low, high); };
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

const std::set<std::string> kStreamOptionNames = {"depth-step", "jpeg-quality", "motion-error"};

const char* kStreamOptionsHelp =
    "stream options (docs/capture.md#compression):\n"
    "  --depth-step CM     radius residual step (0.4)\n"
    "  --jpeg-quality Q    colour images, 1..100 (85)\n"
    "  --motion-error CM   the motion's bake target, max virtual-vertex error (0.05)\n";

capture::CloudStreamOptions StreamOptionsFrom(const Arguments& args) {
  capture::CloudStreamOptions o;
  o.depth_step = args.number("depth-step", 100.0 * o.depth_step) / 100.0;
  if (!(o.depth_step >= 1e-5 && o.depth_step <= 0.1)) throw UsageError("--depth-step must be in [0.001, 10] cm");
  const double q = args.number("jpeg-quality", o.jpeg_quality);
  if (!(q >= 1 && q <= 100) || q != std::floor(q)) throw UsageError("--jpeg-quality must be an integer in [1, 100]");
  o.jpeg_quality = static_cast<int>(q);
  o.motion_error_cm = args.number("motion-error", o.motion_error_cm);
  if (!(o.motion_error_cm > 0 && o.motion_error_cm <= 100)) throw UsageError("--motion-error must be in (0, 100] cm");
  return o;
}

}  // namespace wavanim::cli
