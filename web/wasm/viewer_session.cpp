#include "viewer_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include <nlohmann/json.hpp>

#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/pose_request.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim::web {
namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double Milliseconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string ErrorJson(const std::exception& e) { return Json{{"error", e.what()}}.dump(); }

Json JointsJson(const Skeleton& s) {
  Json joints = Json::array();
  for (const Joint& j : s.joints) joints.push_back({{"name", j.name}, {"parent", j.parent}});
  return joints;
}

int NearestFrame(const Clip& clip, double time) {
  const double f = std::round(time * clip.sample_rate);
  return static_cast<int>(std::clamp(std::isfinite(f) ? f : 0.0, 0.0, static_cast<double>(std::max(0, clip.frame_count - 1))));
}

// The joints of the legs (the thighs' subtrees) and the root: the lower body
// of an upper/lower blend mask. Without thighs the root alone.
std::vector<float> LowerBodyWeights(const Skeleton& s) {
  std::vector<float> lower(static_cast<std::size_t>(s.joint_count()), 0.0f);
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.joints[static_cast<std::size_t>(j)].parent < 0) lower[static_cast<std::size_t>(j)] = 1.0f;
  for (const int thigh : FindHumanoidBone(s, HumanoidBone::kThigh))
    if (thigh >= 0) SetSubtreeWeight(s, s.joints[static_cast<std::size_t>(thigh)].name, 1.0f, lower);
  return lower;
}

}  // namespace

ViewerSession::Entry& ViewerSession::At(int id) {
  if (id < 0 || id >= static_cast<int>(clips_.size())) throw Error("no clip " + std::to_string(id));
  return *clips_[static_cast<std::size_t>(id)];
}

std::string ViewerSession::Open(const std::string& path) {
  try {
    auto entry = std::make_unique<Entry>();
    entry->clip = ImportClip(path);
    const Clip& c = entry->clip.clip;
    Json j;
    j["id"] = static_cast<int>(clips_.size());
    j["name"] = path.substr(path.find_last_of('/') + 1);
    j["format"] = SourceFormatName(entry->clip.source.format);
    j["frames"] = c.frame_count;
    j["rate"] = c.sample_rate;
    j["duration"] = c.duration();
    j["up_axis"] = RestPoseUpAxis(*c.skeleton);
    j["unit"] = entry->clip.source.unit_name;
    j["joints"] = JointsJson(*c.skeleton);
    if (const auto& w = entry->clip.source.wclip) {
      j["wclip"] = {{"coding", w->file_coding}, {"loaded_form", w->loaded_form}, {"file_bytes", w->file_bytes},
                    {"loaded_bytes", w->loaded_bytes}, {"levels_of_detail", w->levels_of_detail}};
      // The runtime samples it too (the decoded clip above is the reference decoder's).
      entry->compressed = std::make_unique<WclipSampler>();
      entry->compressed->LoadFile(path);
    }
    clips_.push_back(std::move(entry));
    return j.dump();
  } catch (const std::exception& e) {
    return ErrorJson(e);
  }
}

void ViewerSession::FramePositions(const Clip& clip, int frame, std::vector<float>* out) {
  const Skeleton& s = *clip.skeleton;
  std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count())), model(local.size());
  ClipFrameLocalPose<double>(clip, frame, local);
  LocalToModelTransforms<double>(s, local, model);
  out->resize(3 * model.size());
  for (std::size_t j = 0; j < model.size(); ++j)
    for (int a = 0; a < 3; ++a) (*out)[3 * j + static_cast<std::size_t>(a)] = static_cast<float>(model[j].translation[a]);
}

const std::vector<float>& ViewerSession::SourcePositions(int id, double time) {
  const Clip& c = At(id).clip.clip;
  FramePositions(c, NearestFrame(c, time), &positions_);
  return positions_;
}

std::string ViewerSession::Report(Entry& e, std::size_t asset_bytes, const ErrorReport& error, const FootContactReport& feet,
                                  const std::vector<BakeResult::LevelOfDetail>& levels, double bake_ms) {
  const Clip& original = e.clip.clip;
  Json j;
  j["bytes"] = asset_bytes;
  j["runtime_bytes"] = e.compressed->clip().size_bytes();
  j["raw_bytes"] = RawClipBytes(original);
  j["ratio"] = RawClipBytes(original) / static_cast<double>(std::max<std::size_t>(1, asset_bytes));
  j["ep_cm"] = error.positional_distortion_cm;
  j["max_joint_error_cm"] = error.max_joint_error_cm;
  j["max_vv_error_cm"] = error.max_virtual_vertex_error_cm;
  j["foot_contact_frames"] = feet.contact_frames;
  j["foot_contact_error_cm"] = feet.mean_error_cm;
  // Per level of detail, the joints' errors as the runtime samples that level
  // at every frame (and, for a bake, the codec's own figures for it).
  Json lods = Json::array();
  const int joints = original.skeleton->joint_count();
  const std::vector<glm::dvec3> source = ComputeClipJointPositions(original);  // frame-major, once for every level
  std::vector<float> sampled(3 * static_cast<std::size_t>(joints));
  for (int lod = 0; lod <= e.compressed->clip().detail_levels(); ++lod) {
    double sum = 0.0, worst = 0.0;
    for (int f = 0; f < original.frame_count; ++f) {
      e.compressed->SamplePositions(static_cast<float>(f / original.sample_rate), false, lod, sampled);
      for (std::size_t k = 0; k < static_cast<std::size_t>(joints); ++k) {
        const glm::dvec3& p = source[static_cast<std::size_t>(f) * static_cast<std::size_t>(joints) + k];
        const double d = 100.0 * std::hypot(p.x - sampled[3 * k], p.y - sampled[3 * k + 1], p.z - sampled[3 * k + 2]);
        sum += d;
        worst = std::max(worst, d);
      }
    }
    Json l = {{"mean_joint_error_cm", sum / std::max(1, original.frame_count * joints)}, {"max_joint_error_cm", worst}};
    if (lod < static_cast<int>(levels.size())) {
      const BakeResult::LevelOfDetail& b = levels[static_cast<std::size_t>(lod)];
      l["ep_cm"] = b.ep_cm;
      l["max_vv_error_cm"] = b.max_vv_error_cm;
      l["bytes"] = b.bytes;
    }
    lods.push_back(l);
  }
  j["levels_of_detail"] = lods;
  j["bake_ms"] = bake_ms;
  return j.dump();
}

std::string ViewerSession::Bake(int id, double max_error_cm) {
  try {
    Entry& e = At(id);
    if (!(max_error_cm > 0.0) || !std::isfinite(max_error_cm)) throw Error("the error target must be a positive number of cm");
    BakeSettings settings;
    settings.target = BakeTarget::kMaxVirtualVertexError;
    settings.value = max_error_cm;
    if (!e.clip.source.acl_vertex_distance_cm.empty()) settings.per_joint_shell_cm = e.clip.source.acl_vertex_distance_cm;
    const auto start = Clock::now();
    const BakeResult result = BakeWaveletClip(e.clip.clip, settings);
    const double ms = Milliseconds(start, Clock::now());
    e.compressed = std::make_unique<WclipSampler>();
    e.compressed->Load({reinterpret_cast<const std::byte*>(result.bytes.data()), result.bytes.size()}, e.clip.source.path + " (baked)");
    return Report(e, result.bytes.size(), result.error, result.foot_contact, result.levels_of_detail, ms);
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

std::string ViewerSession::Pair(int id, int wclip_id) {
  try {
    Entry& e = At(id);
    Entry& w = At(wclip_id);
    if (!w.compressed) throw Error(w.clip.source.path + " is not a .wclip");
    if (std::string why = w.compressed->clip().CheckSkeleton(*e.clip.clip.skeleton); !why.empty())
      throw Error(w.clip.source.path + " does not play on " + e.clip.source.path + "'s skeleton: " + why);
    const std::string bytes = ReadFileBytes(w.clip.source.path);
    e.compressed = std::make_unique<WclipSampler>();
    e.compressed->Load({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, w.clip.source.path, e.clip.clip.skeleton.get());
    // The asset as the reference decoder reads it (foot corrections applied), measured as `wavanim eval` does.
    ErrorMetricsOptions metric_options;
    if (!e.clip.source.acl_vertex_distance_cm.empty()) metric_options.per_joint_shell_cm = e.clip.source.acl_vertex_distance_cm;
    const ErrorReport error = MeasureError(e.clip.clip, w.clip.clip, metric_options);
    const FootContactReport feet = MeasureFootContact(e.clip.clip, w.clip.clip, DetectFeet(*e.clip.clip.skeleton));
    return Report(e, bytes.size(), error, feet, {}, 0.0);
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

const std::vector<float>& ViewerSession::CompressedPositions(int id, double time, int lod) {
  Entry& e = At(id);
  compressed_positions_.clear();
  if (!e.compressed) return compressed_positions_;
  compressed_positions_.resize(3 * static_cast<std::size_t>(e.compressed->skeleton().joint_count()));
  const int level = std::clamp(lod, 0, e.compressed->clip().detail_levels());
  e.compressed->SamplePositions(static_cast<float>(time), false, level, compressed_positions_);
  return compressed_positions_;
}

const std::vector<float>& ViewerSession::JointErrors(int id, double time, int lod) {
  Entry& e = At(id);
  errors_.clear();
  if (!e.compressed) return errors_;
  const Clip& c = e.clip.clip;
  const int frame = NearestFrame(c, time);
  FramePositions(c, frame, &positions_);
  CompressedPositions(id, frame / c.sample_rate, lod);
  errors_.resize(positions_.size() / 3);
  for (std::size_t j = 0; j < errors_.size(); ++j) {
    const float dx = positions_[3 * j] - compressed_positions_[3 * j], dy = positions_[3 * j + 1] - compressed_positions_[3 * j + 1],
                dz = positions_[3 * j + 2] - compressed_positions_[3 * j + 2];
    errors_[j] = 100.0f * std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return errors_;
}

const Clip& ViewerSession::OnSkeletonOf(int a, int b) {
  const Clip& ca = At(a).clip.clip;
  const Clip& cb = At(b).clip.clip;
  if (cb.skeleton->LayoutHash() == ca.skeleton->LayoutHash()) return cb;
  auto it = std::find_if(retargeted_.begin(), retargeted_.end(), [&](const Retargeted& r) { return r.a == a && r.b == b; });
  if (it == retargeted_.end()) {
    retargeted_.push_back({a, b, RetargetClip(cb, ca.skeleton, FindRetargetMap(*cb.skeleton, *ca.skeleton))});
    it = retargeted_.end() - 1;
  }
  return it->clip;
}

const std::vector<SkinnedMesh>& ViewerSession::MeshesOf(Entry& e) {
  if (!e.meshes_read) {
    e.meshes_read = true;
    if (e.clip.source.format == SourceFormat::kGltf) {
      try {
        e.meshes = ReadGltfSkinnedMeshes(e.clip);
      } catch (const ImportError&) {
        e.meshes.clear();  // a glTF of a skeleton alone: no mesh to show
      }
    }
  }
  return e.meshes;
}

std::string ViewerSession::Meshes(int id) {
  try {
    Json meshes = Json::array();
    for (const SkinnedMesh& m : MeshesOf(At(id)))
      meshes.push_back({{"vertices", m.positions.size()}, {"triangles", m.triangles.size() / 3},
                        {"colour", {m.base_colour.r, m.base_colour.g, m.base_colour.b, m.base_colour.a}}});
    return Json{{"meshes", meshes}}.dump();
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

const std::vector<std::uint32_t>& ViewerSession::MeshTriangles(int id, int mesh) {
  const std::vector<SkinnedMesh>& meshes = MeshesOf(At(id));
  if (mesh < 0 || mesh >= static_cast<int>(meshes.size())) throw Error("no mesh " + std::to_string(mesh));
  return meshes[static_cast<std::size_t>(mesh)].triangles;
}

const std::vector<float>& ViewerSession::SkinnedVertices(int mesh_id, int mesh, int motion_id, double time) {
  const std::vector<SkinnedMesh>& meshes = MeshesOf(At(mesh_id));
  if (mesh < 0 || mesh >= static_cast<int>(meshes.size())) throw Error("no mesh " + std::to_string(mesh));
  const SkinnedMesh& m = meshes[static_cast<std::size_t>(mesh)];
  const Clip& motion = OnSkeletonOf(mesh_id, motion_id);
  const Skeleton& s = *motion.skeleton;
  std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count()));
  std::vector<glm::dmat4> model(local.size()), skin(local.size());
  ClipFrameLocalPose<double>(motion, NearestFrame(motion, time), local);
  LocalToModel<double>(s, local, model);
  for (std::size_t j = 0; j < model.size() && j < m.inverse_bind.size(); ++j) skin[j] = model[j] * glm::dmat4(m.inverse_bind[j]);
  skinned_.resize(3 * m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    glm::dvec4 p(0.0);
    const glm::dvec4 bind(glm::dvec3(m.positions[v]), 1.0);
    for (int k = 0; k < 4; ++k) {
      const double w = m.weights[v][k];
      if (w > 0.0) p += w * (skin[static_cast<std::size_t>(m.joints[v][k])] * bind);
    }
    for (int a = 0; a < 3; ++a) skinned_[3 * v + static_cast<std::size_t>(a)] = static_cast<float>(p[a]);
  }
  return skinned_;
}

const std::vector<float>& ViewerSession::Blend(int a, int b, double time_a, double time_b, double weight, int mask) {
  const Clip& ca = At(a).clip.clip;
  const Clip* cb = &OnSkeletonOf(a, b);
  const Skeleton& s = *ca.skeleton;
  const std::size_t n = static_cast<std::size_t>(s.joint_count());
  std::vector<Transform> pa(n), pb(n), rest(n), out(n), model(n);
  ClipFrameLocalPose<float>(ca, NearestFrame(ca, time_a), pa);
  ClipFrameLocalPose<float>(*cb, NearestFrame(*cb, time_b), pb);
  RestPose(s, rest);
  const float w = static_cast<float>(std::clamp(weight, 0.0, 1.0));
  std::vector<float> wa(n, 1.0f - w), wb(n, w);
  if (mask == 1 || mask == 2) {
    const std::vector<float> lower = LowerBodyWeights(s);
    for (std::size_t j = 0; j < n; ++j) {
      const bool b_side = (mask == 1) != (lower[j] > 0.0f);  // mask 1: b on the upper body; 2: on the legs
      wa[j] = b_side ? 1.0f - w : 1.0f;
      wb[j] = b_side ? w : 0.0f;
    }
  }
  const BlendLayer layers[2] = {{pa, 1.0f, wa}, {pb, 1.0f, wb}};
  BlendingJob job;
  job.layers = layers;
  job.rest_pose = rest;
  job.output = out;
  if (!job.Run()) throw Error("the blending job refused its inputs");
  LocalToModelTransforms<float>(s, out, model);
  blend_positions_.resize(3 * n);
  for (std::size_t j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) blend_positions_[3 * j + static_cast<std::size_t>(k)] = model[j].translation[k];
  return blend_positions_;
}

std::string ViewerSession::Crowd(int id, int count, double time, int lod) {
  try {
    Entry& e = At(id);
    if (!e.compressed) throw Error("bake the clip first: the crowd plays its compressed version");
    count = std::clamp(count, 0, 100000);
    const CrowdSampler::Cost cost = crowd_.Run(*e.compressed, count, time, lod);
    return Json{{"characters", count}, {"sample_ms", cost.sample_ms}, {"model_ms", cost.model_ms},
                {"per_character_us", count ? 1000.0 * cost.sample_ms / count : 0.0}}.dump();
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

std::string ViewerSession::TimeSampling(int id, int calls) {
  try {
    Entry& e = At(id);
    if (!e.compressed) throw Error("bake the clip first");
    const WclipSampler::SamplingCost cost = e.compressed->MeasureSamplingCost(std::max(1, calls));
    return Json{{"calls", calls}, {"forward_ns", cost.forward_ns}, {"random_ns", cost.random_ns}}.dump();
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

std::string ViewerSession::LoadPrior(const std::string& path) {
  try {
    auto prior = std::make_shared<PriorAsset>(ReadPriorAssetFile(path));
    Skeleton skeleton;
    const bool has_skeleton = PriorSkeleton(*prior, &skeleton);
    prior_ = std::move(prior);
    return Json{{"dofs", prior_->layout.size()}, {"components", prior_->mfa.component_count()}, {"skeleton", has_skeleton}}.dump();
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

std::string ViewerSession::StartPoser(int id) {
  try {
    auto skeleton = std::make_shared<Skeleton>();
    std::shared_ptr<const PriorAsset> prior;
    std::vector<float> start;
    if (prior_ && PriorSkeleton(*prior_, skeleton.get())) {
      // The prior's own skeleton at rest: Euler angles 0, translations at rest.
      prior = prior_;
      start.assign(static_cast<std::size_t>(skeleton->channel_count()), 0.0f);
      for (int c = 0; c < skeleton->channel_count(); ++c) {
        const Channel& ch = skeleton->channels[static_cast<std::size_t>(c)];
        if (IsTranslation(ch.type)) start[static_cast<std::size_t>(c)] = skeleton->joints[static_cast<std::size_t>(ch.joint)].rest.translation[ChannelComponent(ch.type)];
      }
    } else {
      const Clip& c = At(id).clip.clip;
      *skeleton = *c.skeleton;
      start = c.FrameValues(0);
    }
    poser_ = std::make_unique<Poser>(skeleton, prior);
    poser_skeleton_ = skeleton;
    poser_start_ = start;
    ResetPoser();
    return Json{{"joints", JointsJson(*skeleton)}, {"prior", prior != nullptr}, {"up_axis", RestPoseUpAxis(*skeleton)}}.dump();
  } catch (const std::exception& ex) {
    poser_.reset();
    return ErrorJson(ex);
  }
}

void ViewerSession::ResetPoser() {
  if (poser_) SetPoserPose(poser_start_);
}

void ViewerSession::SetPoserPose(std::vector<float> values) {
  poser_pose_ = std::move(values);
  const std::vector<glm::dvec3> joints = PoseJointPositions(*poser_skeleton_, poser_pose_);
  poser_positions_.resize(3 * joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j)
    for (int k = 0; k < 3; ++k) poser_positions_[3 * j + static_cast<std::size_t>(k)] = static_cast<float>(joints[j][k]);
}

std::string ViewerSession::Solve(const std::string& request_text) {
  try {
    if (!poser_) throw Error("the poser is not started");
    // The constraint-file format of `wavanim pose` (ReadPoseRequest), plus the page's "starts" and "max_iterations".
    PoserOptions options;
    std::vector<Constraint> constraints;
    ReadPoseRequest(request_text, "the page's pose request", *poser_skeleton_, poser_pose_, options, constraints);
    const Json request = Json::parse(request_text);
    options.lm.max_iterations = request.value("max_iterations", 20);
    const int starts = request.value("starts", 0);
    const auto t0 = Clock::now();
    poser_->SetConstraints(std::move(constraints));
    const PoseSolution solution = starts > 0 ? poser_->SolveCold(poser_pose_, options, starts) : poser_->Solve(poser_pose_, options);
    const double ms = Milliseconds(t0, Clock::now());
    SetPoserPose(solution.values);
    return Json{{"ms", ms}, {"iterations", solution.lm.iterations}, {"start", solution.start}, {"energy", solution.energy},
                {"prior_energy", solution.prior_energy}, {"max_point_residual_mm", solution.max_point_residual_mm}}.dump();
  } catch (const std::exception& ex) {
    return ErrorJson(ex);
  }
}

}  // namespace wavanim::web
