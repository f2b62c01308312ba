// The .wpcs stream (seed 000 §4, docs/format.md#wpcs): a point-cloud
// sequence of one tracked subject as
//   - the model: each link's points from the first frame, resampled on a
//     grid around the link's cylinder (angle x length; the radius as a
//     16-bit PNG, the colour as JPEG);
//   - the motion: the tracked clip, baked by this project's wavelet codec
//     (a .wclip inside);
//   - per frame, the prediction residuals: each link's points of that
//     frame resampled on a grid of `residual_percent` % of the model's
//     cells, the radius against the model's as an 8-bit PNG (0: no point
//     in the cell) and the colour against the model's as JPEG, every
//     link's grid stacked in one image per frame.
// Without residuals a frame is the model posed by the motion. The encoder
// computes residuals against what the decoder will have (the decoded model
// and motion), so errors do not accumulate.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavanim/capture/articulated_body.h"
#include "wavanim/capture/point_cloud.h"
#include "wavanim/runtime/clip.h"

namespace wavanim::capture {

struct CloudStreamOptions {
  int residual_percent = 100;  // 0: motion only; 100: a cell per model point; up to 400
  double depth_step = 0.004;   // metres per residual unit (8 bits: +-50 cm at 4 mm)
  int jpeg_quality = 85;
  double motion_error_cm = 0.05;  // the motion's bake target (max virtual-vertex error)
};

struct CloudStreamReport {
  std::size_t bytes = 0, model_bytes = 0, motion_bytes = 0, residual_bytes = 0;
  std::size_t residual_depth_bytes = 0, residual_colour_bytes = 0;  // the two parts of residual_bytes
  std::size_t raw_bytes = 0;  // the input frames as xyz + normal floats + rgb bytes per point
  double ratio() const { return bytes ? static_cast<double>(raw_bytes) / static_cast<double>(bytes) : 0.0; }
};

// `motion`: the tracked clip (one frame per cloud); `link_models`: each
// link's points in its joint's frame (ArticulatedTracker::link_model).
// Throws wavanim::Error on inconsistent input.
std::string EncodeCloudStream(const ArticulatedBody& body, std::span<const PointCloud> link_models, const Clip& motion,
                              std::span<const PointCloud> frames, const CloudStreamOptions& options, CloudStreamReport* report = nullptr);

// A validated stream: every size, offset and count checked before use; the
// CRC over the whole file checked first. Frames decode one at a time.
class CloudStreamReader {
 public:
  // Throws ImportError naming `file` and the byte offset on bad input.
  CloudStreamReader(std::string bytes, const std::string& file);
  ~CloudStreamReader();

  int frame_count() const;
  double sample_rate() const;
  int residual_percent() const;
  const Clip& motion() const;  // decoded, on the embedded skeleton
  // Frame f: with residuals when the stream has them, else the posed model.
  PointCloud DecodeFrame(int f) const;
  PointCloud DecodeFrameWithoutResiduals(int f) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace wavanim::capture
