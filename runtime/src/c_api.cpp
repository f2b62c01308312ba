// The runtime's C API (wavanim/c/wavanim.h) over the C++ jobs.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "wavanim/c/detail/handles.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/clip_events.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim::c_api {

namespace {
thread_local std::string last_error;
}  // namespace

wavanim_status Fail(wavanim_status status, const std::string& message) {
  try {
    last_error = message;
  } catch (...) {
    last_error.clear();
  }
  return status;
}

void Succeed() { last_error.clear(); }

namespace {

// wavanim_transform is laid out as Transform (GLM stores a quaternion as x,
// y, z, w): poses pass between C and the jobs without a copy.
static_assert(sizeof(wavanim_transform) == sizeof(Transform) && offsetof(Transform, rotation) == offsetof(wavanim_transform, rotation) &&
              offsetof(Transform, translation) == offsetof(wavanim_transform, translation) &&
              offsetof(Transform, scale) == offsetof(wavanim_transform, scale));
static_assert(offsetof(glm::quat, x) == 0 && offsetof(glm::quat, w) == 3 * sizeof(float), "GLM_FORCE_QUAT_DATA_WXYZ is not supported");
Transform* AsTransforms(wavanim_transform* t) { return reinterpret_cast<Transform*>(t); }
const Transform* AsTransforms(const wavanim_transform* t) { return reinterpret_cast<const Transform*>(t); }

glm::mat4 MatrixAt(const float* m) { return glm::make_mat4(m); }
void StoreMatrix(const glm::mat4& m, float* out) { std::memcpy(out, glm::value_ptr(m), 16 * sizeof(float)); }

constexpr std::size_t kMaxBlendLayers = 16;
constexpr std::size_t kMaxEventsPerCall = 64;

wavanim_event ToC(const ClipEvent& e) { return {e.time, e.name.data(), e.name.size(), static_cast<int>(e.kind)}; }

wavanim_status Argument(const char* what) { return Fail(WAVANIM_ERROR_ARGUMENT, what); }

// `open` fills the clip; its failures are the bytes' (format) errors: the
// file's own problems are found before it runs.
wavanim_status Load(wavanim_clip** out, const std::function<std::string(WaveletClipFile&)>& open) {
  if (!out) return Argument("out is NULL");
  *out = nullptr;
  return Guard(WAVANIM_ERROR_INTERNAL, [&] {
    auto clip = std::make_unique<wavanim_clip>();
    if (std::string e = open(clip->file); !e.empty()) return Fail(WAVANIM_ERROR_FORMAT, e);
    *out = clip.release();
    Succeed();
    return WAVANIM_OK;
  });
}

// Empty when `path` is a regular file within WaveletClipFile's size cap, else why not.
std::string FileProblem(const char* path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return std::string(path) + ": cannot open (no such file)";
  if (!std::filesystem::is_regular_file(status)) return std::string(path) + ": not a regular file";
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return std::string(path) + ": cannot read its size";
  if (size > WaveletClipFile::kDefaultMaxFileBytes) return std::string(path) + ": " + std::to_string(size) + " bytes exceeds the limit for a clip";
  return {};
}

}  // namespace
}  // namespace wavanim::c_api

using namespace wavanim;
using namespace wavanim::c_api;

extern "C" {

const char* wavanim_last_error(void) { return wavanim::c_api::last_error.c_str(); }

wavanim_status wavanim_clip_load_file(const char* path, wavanim_clip** out) {
  if (!path) return Argument("path is NULL");
  if (out) *out = nullptr;
  const wavanim_status file = Guard(WAVANIM_ERROR_INTERNAL, [&] {
    const std::string problem = FileProblem(path);
    return problem.empty() ? WAVANIM_OK : Fail(WAVANIM_ERROR_FILE, problem);
  });
  if (file != WAVANIM_OK) return file;
  return Load(out, [path](WaveletClipFile& f) { return f.Open(path); });
}

wavanim_status wavanim_clip_load_memory(const void* bytes, size_t size, wavanim_clip** out) {
  if (!bytes && size) return Argument("bytes is NULL");
  return Load(out, [bytes, size](WaveletClipFile& f) {
    return f.Assign({static_cast<const std::byte*>(bytes), size}, "clip in memory");
  });
}

void wavanim_clip_destroy(wavanim_clip* clip) { delete clip; }
int wavanim_clip_joint_count(const wavanim_clip* clip) { return clip ? clip->file.clip().joint_count() : 0; }
int wavanim_clip_frame_count(const wavanim_clip* clip) { return clip ? clip->file.clip().frame_count() : 0; }
float wavanim_clip_sample_rate(const wavanim_clip* clip) { return clip ? clip->file.clip().sample_rate() : 0.0f; }
float wavanim_clip_duration(const wavanim_clip* clip) { return clip ? clip->file.clip().duration() : 0.0f; }
size_t wavanim_clip_size_bytes(const wavanim_clip* clip) { return clip ? clip->file.clip().size_bytes() : 0; }

wavanim_status wavanim_skeleton_from_clip(const wavanim_clip* clip, wavanim_skeleton** out) {
  if (!clip || !out) return Argument("clip or out is NULL");
  *out = nullptr;
  return Guard(WAVANIM_ERROR_INTERNAL, [&] {
    auto s = std::make_unique<wavanim_skeleton>();
    s->skeleton = std::make_shared<Skeleton>();
    if (std::string e = ReadEmbeddedSkeleton(clip->file.clip(), s->skeleton.get()); !e.empty()) return Fail(WAVANIM_ERROR_FORMAT, e);
    s->rest.resize(static_cast<std::size_t>(s->skeleton->joint_count()));
    RestPose(*s->skeleton, s->rest);
    *out = s.release();
    Succeed();
    return WAVANIM_OK;
  });
}

void wavanim_skeleton_destroy(wavanim_skeleton* skeleton) { delete skeleton; }
int wavanim_skeleton_joint_count(const wavanim_skeleton* s) { return s ? s->skeleton->joint_count() : 0; }
int wavanim_skeleton_channel_count(const wavanim_skeleton* s) { return s ? s->skeleton->channel_count() : 0; }

const char* wavanim_skeleton_joint_name(const wavanim_skeleton* s, int joint) {
  if (!s || joint < 0 || joint >= s->skeleton->joint_count()) return nullptr;
  return s->skeleton->joints[static_cast<std::size_t>(joint)].name.c_str();
}

int wavanim_skeleton_joint_parent(const wavanim_skeleton* s, int joint) {
  if (!s || joint < 0 || joint >= s->skeleton->joint_count()) return -1;
  return s->skeleton->joints[static_cast<std::size_t>(joint)].parent;
}

int wavanim_skeleton_find_joint(const wavanim_skeleton* s, const char* name) {
  return s && name ? s->skeleton->FindJoint(name) : -1;
}

wavanim_status wavanim_clip_check_skeleton(const wavanim_clip* clip, const wavanim_skeleton* skeleton) {
  if (!clip || !skeleton) return Argument("clip or skeleton is NULL");
  if (std::string e = clip->file.clip().CheckSkeleton(*skeleton->skeleton); !e.empty()) return Fail(WAVANIM_ERROR_MISMATCH, e);
  Succeed();
  return WAVANIM_OK;
}

wavanim_status wavanim_skeleton_rest_pose(const wavanim_skeleton* skeleton, wavanim_transform* out, size_t count) {
  if (!skeleton || !out) return Argument("skeleton or out is NULL");
  if (count < skeleton->rest.size()) return Argument("out holds fewer transforms than the skeleton has joints");
  std::copy(skeleton->rest.begin(), skeleton->rest.end(), AsTransforms(out));
  Succeed();
  return WAVANIM_OK;
}

wavanim_status wavanim_skeleton_pose_from_channels(const wavanim_skeleton* skeleton, const float* values, size_t value_count,
                                                   wavanim_transform* out, size_t count) {
  if (!skeleton || !values || !out) return Argument("skeleton, values or out is NULL");
  const Skeleton& s = *skeleton->skeleton;
  if (value_count < static_cast<std::size_t>(s.channel_count())) return Argument("fewer values than the skeleton has channels");
  if (count < static_cast<std::size_t>(s.joint_count())) return Argument("out holds fewer transforms than the skeleton has joints");
  return Guard(WAVANIM_ERROR_INTERNAL, [&] {
    const std::vector<Transform> local(static_cast<std::size_t>(s.joint_count()));
    ComputeLocalPose<float>(s, values, 1, std::span<Transform>(AsTransforms(out), local.size()));
    Succeed();
    return WAVANIM_OK;
  });
}

wavanim_status wavanim_context_create(const wavanim_clip* clip, wavanim_context** out) {
  if (!clip || !out) return Argument("clip or out is NULL");
  *out = nullptr;
  return Guard(WAVANIM_ERROR_INTERNAL, [&] {
    auto c = std::make_unique<wavanim_context>();
    c->context.Reserve(clip->file.clip());
    *out = c.release();
    Succeed();
    return WAVANIM_OK;
  });
}

void wavanim_context_destroy(wavanim_context* context) { delete context; }

wavanim_status wavanim_sample(const wavanim_clip* clip, const wavanim_skeleton* skeleton, wavanim_context* context, float time,
                              int loop, wavanim_transform* out, size_t count) {
  if (!clip || !skeleton || !context || !out) return Argument("clip, skeleton, context or out is NULL");
  const WaveletClip& c = clip->file.clip();
  if (count < static_cast<std::size_t>(c.joint_count())) return Argument("out holds fewer transforms than the clip has joints");
  if (skeleton->skeleton->joint_count() != c.joint_count() || skeleton->skeleton->LayoutHash() != c.skeleton_hash())
    return Fail(WAVANIM_ERROR_MISMATCH, "the clip was baked for another skeleton");
  if (!context->context.Fits(c)) return Argument("the context was not created for this clip");
  SamplingJob job;
  job.clip = &c;
  job.skeleton = skeleton->skeleton.get();
  job.time = time;
  job.loop = loop != 0;
  job.context = &context->context;
  job.output = {AsTransforms(out), count};
  if (!job.Run()) return Argument("the sampling job did not validate (a time that is not finite?)");
  Succeed();
  return WAVANIM_OK;
}

wavanim_status wavanim_blend(const wavanim_skeleton* skeleton, const wavanim_transform* const* poses, const float* weights,
                             const float* const* joint_weights, size_t layer_count, wavanim_transform* out, size_t count) {
  if (!skeleton || !poses || !weights || !out) return Argument("skeleton, poses, weights or out is NULL");
  if (layer_count == 0 || layer_count > kMaxBlendLayers) return Argument("the layer count is not in [1, 16]");
  const std::size_t n = skeleton->rest.size();
  if (count < n) return Argument("out holds fewer transforms than the skeleton has joints");
  BlendLayer layers[kMaxBlendLayers];
  for (std::size_t l = 0; l < layer_count; ++l) {
    if (!poses[l]) return Argument("a pose is NULL");
    layers[l].pose = {AsTransforms(poses[l]), n};
    layers[l].weight = weights[l];
    if (joint_weights && joint_weights[l]) layers[l].joint_weights = {joint_weights[l], n};
  }
  BlendingJob job;
  job.layers = {layers, layer_count};
  job.rest_pose = skeleton->rest;
  job.output = {AsTransforms(out), n};
  if (!job.Run()) return Argument("the blending job did not validate (a weight that is negative or not finite?)");
  Succeed();
  return WAVANIM_OK;
}

wavanim_status wavanim_local_to_model(const wavanim_skeleton* skeleton, const wavanim_transform* local, float* model, size_t count) {
  if (!skeleton || !local || !model) return Argument("skeleton, local or model is NULL");
  const Skeleton& s = *skeleton->skeleton;
  const std::size_t n = static_cast<std::size_t>(s.joint_count());
  if (count < n) return Argument("fewer joints given than the skeleton has");
  for (std::size_t j = 0; j < n; ++j) {
    glm::mat4 m = ToMatrix(AsTransforms(local)[j]);
    const int p = s.joints[j].parent;
    if (p >= 0) m = MatrixAt(model + 16 * static_cast<std::size_t>(p)) * m;
    StoreMatrix(m, model + 16 * j);
  }
  Succeed();
  return WAVANIM_OK;
}

wavanim_status wavanim_skinning_matrices(const float* model, size_t joint_count, const int* skin_joints, const float* inverse_bind,
                                         float* out, size_t skin_count) {
  if (!model || !skin_joints || !inverse_bind || !out) return Argument("model, skin_joints, inverse_bind or out is NULL");
  for (std::size_t i = 0; i < skin_count; ++i) {
    if (skin_joints[i] < 0 || static_cast<std::size_t>(skin_joints[i]) >= joint_count) return Argument("a skin joint is out of range");
    StoreMatrix(MatrixAt(model + 16 * static_cast<std::size_t>(skin_joints[i])) * MatrixAt(inverse_bind + 16 * i), out + 16 * i);
  }
  Succeed();
  return WAVANIM_OK;
}

wavanim_status wavanim_root_motion_create(const wavanim_clip* clip, wavanim_root_motion** out) {
  if (!clip || !out) return Argument("clip or out is NULL");
  *out = nullptr;
  return Guard(WAVANIM_ERROR_INTERNAL, [&] {
    auto r = std::make_unique<wavanim_root_motion>();
    if (std::string e = r->track.Bind(clip->file.clip()); !e.empty()) return Fail(WAVANIM_ERROR_FORMAT, e);
    r->context.Reserve(r->track.clip());
    *out = r.release();
    Succeed();
    return WAVANIM_OK;
  });
}

void wavanim_root_motion_destroy(wavanim_root_motion* root_motion) { delete root_motion; }

wavanim_status wavanim_root_motion_delta(wavanim_root_motion* root_motion, float from, float to, int loop, wavanim_transform* out) {
  if (!root_motion || !out) return Argument("root_motion or out is NULL");
  Transform delta;
  RootMotionJob job;
  job.track = &root_motion->track;
  job.from = from;
  job.to = to;
  job.loop = loop != 0;
  job.context = &root_motion->context;
  job.output = &delta;
  if (!job.Run()) return Argument("the root-motion job did not validate (a time that is not finite?)");
  *AsTransforms(out) = delta;
  Succeed();
  return WAVANIM_OK;
}

int wavanim_clip_event_count(const wavanim_clip* clip) { return clip ? clip->file.clip().annotations().event_count() : 0; }

wavanim_status wavanim_clip_event(const wavanim_clip* clip, int index, wavanim_event* out) {
  if (!clip || !out) return Argument("clip or out is NULL");
  if (index < 0 || index >= clip->file.clip().annotations().event_count()) return Argument("event index out of range");
  *out = ToC(clip->file.clip().annotations().event(index));
  Succeed();
  return WAVANIM_OK;
}

int wavanim_events_crossed(const wavanim_clip* clip, float from, float to, int loop, wavanim_event* out, size_t capacity) {
  if (!clip || (!out && capacity)) {
    Argument("clip is NULL, or out is NULL with a capacity");
    return -1;
  }
  ClipEvent buffer[kMaxEventsPerCall];  // no allocation: at most this many are written per call
  const std::size_t room = std::min<std::size_t>(capacity, kMaxEventsPerCall);
  const int crossed = EventsCrossed(clip->file.clip(), from, to, loop != 0, std::span<ClipEvent>(buffer, room));
  for (std::size_t i = 0; i < room && i < static_cast<std::size_t>(crossed); ++i) out[i] = ToC(buffer[i]);
  Succeed();
  return crossed;
}

}  // extern "C"
