// What the browser viewer (web/) runs in WebAssembly: the project's readers,
// codec, runtime and poser behind a small API of ids, JSON and float arrays
// that the page calls through bindings.cpp. Files are read from the module's
// in-memory file system, where the page writes what it fetched or was
// dropped. Every call that can fail on the input returns JSON with "error"
// (the reader's message) instead of throwing into JavaScript.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/crowd_sampler.h"
#include "wavanim/bake/imported_clip.h"
#include "wavanim/bake/import/gltf_mesh.h"
#include "wavanim/bake/wclip_sampler.h"
#include "wavanim/ik/poser.h"
#include "wavanim/pose_prior/prior_asset.h"
#include "wavanim/runtime/sampling_job.h"

namespace wavanim::web {

class ViewerSession {
 public:
  // Imports a clip file (.bvh, .amc beside its .asf, .gltf/.glb, .wclip):
  // {"id", "name", "format", "frames", "rate", "duration", "up_axis",
  //  "joints": [{"name", "parent"}], "wclip": {...} for a .wclip}.
  std::string Open(const std::string& path);
  // Model-space joint positions (x, y, z per joint, metres) of clip `id`'s
  // source frame nearest `time`.
  const std::vector<float>& SourcePositions(int id, double time);

  // Bakes clip `id` with the codec's defaults at `max_error_cm` (the max
  // virtual-vertex error target) and keeps the asset as its compressed
  // version: {"bytes", "runtime_bytes", "raw_bytes", "ratio", "ep_cm", "max_joint_error_cm",
  // "max_vv_error_cm", "foot_contact_error_cm", "levels_of_detail": [{"mean_joint_error_cm",
  // "max_joint_error_cm" as the runtime samples that level; a bake's "ep_cm", "max_vv_error_cm",
  // "bytes" read}], "bake_ms"}.
  std::string Bake(int id, double max_error_cm);
  // Uses the .wclip clip `wclip_id` as the compressed version of `id` (same
  // skeleton); measures it as Bake does.
  std::string Pair(int id, int wclip_id);
  // The compressed version sampled by the runtime at `time` (the level of
  // detail `lod`), as SourcePositions; empty before Bake or Pair.
  const std::vector<float>& CompressedPositions(int id, double time, int lod);
  // Per joint, the distance (cm) between source and compressed at the frame nearest `time`.
  const std::vector<float>& JointErrors(int id, double time, int lod);

  // Clip `b` blended into clip `a` (retargeted onto a's skeleton when they
  // differ) at their frames nearest the times: `mask` 0 = whole body
  // (a * (1 - weight) + b * weight), 1 = b's upper body over a's legs at
  // `weight`, 2 = b's legs under a's upper body. Positions on a's skeleton.
  const std::vector<float>& Blend(int a, int b, double time_a, double time_b, double weight, int mask);

  // `count` characters playing clip `id`'s compressed version (looping, each
  // at its own phase) at `time`: sampled and put in model space.
  // {"characters", "sample_ms", "model_ms", "per_character_us"}; the
  // positions (character, joint, xyz) in CrowdPositions.
  std::string Crowd(int id, int count, double time, int lod);
  std::span<const float> CrowdPositions() const { return crowd_.positions(); }

  // The sampling cost of clip `id`'s compressed version, as `wavanim sample --timing`
  // measures it natively: {"forward_ns", "random_ns", "calls"}.
  std::string TimeSampling(int id, int calls);

  // The skinned meshes of glTF clip `id`: {"meshes": [{"vertices", "triangles",
  // "colour": [r, g, b, a]}]} ({"meshes": []} for a clip without one).
  std::string Meshes(int id);
  const std::vector<std::uint32_t>& MeshTriangles(int id, int mesh);
  // The vertices (x, y, z each, model space) of mesh `mesh` of glTF clip
  // `mesh_id` skinned by clip `motion_id`'s frame nearest `time` — retargeted
  // onto the mesh's skeleton (FindRetargetMap, RetargetClip) when the two
  // skeletons differ.
  const std::vector<float>& SkinnedVertices(int mesh_id, int mesh, int motion_id, double time);

  // Reads a .wprior: {"dofs", "components", "skeleton": true when it holds its training skeleton}.
  std::string LoadPrior(const std::string& path);
  // Starts posing: on the prior's training skeleton when it has one (its rest
  // pose), else on clip `id`'s skeleton at its first frame with plain IK.
  // {"joints": [{"name", "parent"}], "prior": bool, "up_axis"}.
  std::string StartPoser(int id);
  // One solve. `request`: the constraint file of `wavanim pose`
  // (docs/poser.md#constraint-files: "camera", "weights", "constraints" with
  // joints by name), plus "starts" (> 0: a cold solve from that many
  // component means; 0, the default: warm from the current pose) and
  // "max_iterations" (default 20). Answers {"ms", "iterations", "start",
  // "energy", "prior_energy", "max_point_residual_mm"}; the pose in PoserPositions.
  std::string Solve(const std::string& request);
  const std::vector<float>& PoserPositions() const { return poser_positions_; }
  // Back to the pose StartPoser began from.
  void ResetPoser();

 private:
  struct Entry {
    ImportedClip clip;
    std::unique_ptr<WclipSampler> compressed;  // the baked or paired version
    std::vector<SkinnedMesh> meshes;             // glTF: read on first use
    bool meshes_read = false;
  };
  Entry& At(int id);
  std::string Report(Entry& e, std::size_t asset_bytes, const ErrorReport& error, const FootContactReport& feet,
                     const std::vector<BakeResult::LevelOfDetail>& levels, double bake_ms);
  void FramePositions(const Clip& clip, int frame, std::vector<float>* out);
  const std::vector<SkinnedMesh>& MeshesOf(Entry& e);
  // Clip b on clip a's skeleton: b itself when they share the layout, else its retargeted copy (cached).
  const Clip& OnSkeletonOf(int a, int b);
  // The poser's current pose and, from it, PoserPositions.
  void SetPoserPose(std::vector<float> values);

  std::vector<std::unique_ptr<Entry>> clips_;
  std::vector<float> positions_, compressed_positions_, errors_, blend_positions_, skinned_;
  // Retargeted blend sources, by (a, b).
  struct Retargeted {
    int a, b;
    Clip clip;
  };
  std::vector<Retargeted> retargeted_;
  CrowdSampler crowd_;

  std::shared_ptr<const PriorAsset> prior_;
  std::shared_ptr<const Skeleton> poser_skeleton_;
  std::unique_ptr<Poser> poser_;
  std::vector<float> poser_start_, poser_pose_, poser_positions_;
};

}  // namespace wavanim::web
