// Synthetic captures with ground truth, the paper's protocol (seed 000 §5.1):
// the surface of an articulated body (capsules around the bones of any
// skeleton, articulated_body.h) posed by mocap, seen by calibrated depth
// cameras on a ring around the subject: only what a camera sees is kept
// (a z-buffer per camera), each point moved along its camera ray by the
// depth noise, tiles of a camera's image lost (stereo holes), then a
// fraction of the points removed at random. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "wavanim/capture/articulated_body.h"
#include "wavanim/capture/point_cloud.h"
#include "wavanim/runtime/clip.h"

namespace wavanim::capture {

struct DepthCamera {
  glm::dvec3 position{0.0}, target{0.0};
  double fov_degrees = 60.0;
  int resolution = 176;  // square image: pixels on a side
};

struct CloudSynthesisOptions {
  int points = 10000;         // visible surface points per frame, before the drop
  double drop = 0.75;         // fraction of them removed at random (the paper: 75 %)
  double noise_cm = 0.0;      // depth noise (standard deviation along the camera ray)
  double holes = 0.02;        // fraction of each camera's 8x8-pixel tiles that return nothing
  int cameras = 10;
  double camera_distance = 3.0;  // metres from the subject's mean root position
  std::uint64_t seed = 1;
};

// `count` cameras evenly spaced on a horizontal ring around `center` at
// `distance` (at least 1.7 body heights, so that the body fills no more than
// the view), at 0.72 of the body's height above `floor_y` (about the
// shoulders), looking at the middle of the body's height above `center`.
std::vector<DepthCamera> RingOfCameras(const glm::dvec3& center, double body_height, double floor_y, int count, double distance);
// The ring around a clip: centred on its joints' mean over every frame, its
// floor the lowest joint's level.
std::vector<DepthCamera> RingOfCamerasAround(const Clip& clip, double body_height, int count, double distance);

// A point of a subject's surface, before the cameras.
struct SurfacePoint {
  glm::dvec3 position{0.0}, normal{0.0, 1.0, 0.0};
  Rgb colour{128, 128, 128};
};

// `count` random candidates on the union of the capsules' surfaces (those
// inside another capsule left out), posed by `model` (model matrices of
// every joint), coloured by the capsules' striped texture.
std::vector<SurfacePoint> SampleCapsuleSurface(const ArticulatedBody& body, std::span<const glm::dmat4> model, int count, std::uint64_t seed,
                                               std::uint64_t frame_index);

// What the cameras make of a surface: the visible candidates (z-buffer per
// camera, holes), `options.points` of them, the drop, the depth noise.
// Needs candidates well beyond `options.points` (three times is enough).
PointCloud SeenByCameras(std::span<const SurfacePoint> surface, std::span<const DepthCamera> cameras, const CloudSynthesisOptions& options,
                         std::uint64_t frame_index);

// One frame of the capsule body: SampleCapsuleSurface with three candidates
// a wanted point, then SeenByCameras.
PointCloud SynthesizeCloud(const ArticulatedBody& body, std::span<const glm::dmat4> model, std::span<const DepthCamera> cameras,
                           const CloudSynthesisOptions& options, std::uint64_t frame_index);

// The clip at `rate`: the source frame nearest each output time (no
// interpolation, so the truth is the mocap itself). Rates above the
// source's keep the source rate.
Clip SubsampleClip(const Clip& clip, double rate);
// Frames [first, first + count) of a clip (clamped to its frames).
Clip ClipFrames(const Clip& clip, int first, int count);

std::string CamerasJson(std::span<const DepthCamera> cameras, double rate, const CloudSynthesisOptions& options);

}  // namespace wavanim::capture
