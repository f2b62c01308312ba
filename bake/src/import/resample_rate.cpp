#include "resample_rate.h"

#include <algorithm>
#include <cmath>

#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"

namespace wavanim {

double ResampleRate(double requested, double densest, const std::string& file) {
  double rate = requested;
  if (!(rate > 0)) {
    rate = densest > 0 ? densest : 30.0;
    if (std::abs(rate - std::round(rate)) < 1e-3 * rate) rate = std::round(rate);
    rate = std::clamp(rate, 0.01, 480.0);
  }
  if (const std::string problem = SampleRateProblem(rate); !problem.empty()) throw ImportError(file, "", "--gltf-fps: " + problem);
  return rate;
}

}  // namespace wavanim
