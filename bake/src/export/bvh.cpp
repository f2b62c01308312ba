#include "wavanim/bake/export/bvh.h"

#include <cmath>
#include <numbers>
#include <unordered_set>

#include "wavanim/base/atomic_file.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/base/number_format.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {

namespace {

bool IsIdentity(const glm::quat& q) { return std::abs(std::abs(q.w) - 1.0f) < 1e-7f; }

const char* BvhChannelName(ChannelType t) {
  switch (t) {
    case ChannelType::kTranslationX: return "Xposition";
    case ChannelType::kTranslationY: return "Yposition";
    case ChannelType::kTranslationZ: return "Zposition";
    case ChannelType::kEulerX: return "Xrotation";
    case ChannelType::kEulerY: return "Yrotation";
    case ChannelType::kEulerZ: return "Zrotation";
    default: return "";
  }
}

// What one BVH joint writes per frame.
struct JointLayout {
  std::vector<ChannelType> channels;  // in BVH order
  bool copy_source = false;           // values are the source channels verbatim
};

std::vector<JointLayout> PlanLayout(const Skeleton& skeleton) {
  std::vector<JointLayout> layout(skeleton.joints.size());
  std::vector<std::vector<ChannelType>> channels_of(skeleton.joints.size());  // in source order
  for (const Channel& ch : skeleton.channels) channels_of[ch.joint].push_back(ch.type);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints[j];
    bool bvh_expressible = IsIdentity(joint.pre_rotation) && IsIdentity(joint.post_rotation) &&
                           IsIdentity(joint.rest.rotation) && !skeleton.HasQuaternionRotation(j);
    std::vector<ChannelType> own = channels_of[j];
    for (const ChannelType t : own)
      if (IsScale(t)) bvh_expressible = false;
    if (bvh_expressible) {
      // BVH composes rotations in the order it lists them: put the Euler
      // channels in the joint's rotation order (a BVH source already has them
      // so; an ASF root lists RX RY RZ for Rz Ry Rx).
      const auto axes = RotationOrderAxes(joint.rotation_order);
      std::vector<ChannelType> euler;
      for (const int axis : axes)
        for (const ChannelType t : own)
          if (IsEuler(t) && ChannelComponent(t) == axis) euler.push_back(t);
      std::size_t next = 0;
      for (ChannelType& t : own)
        if (IsEuler(t)) t = euler[next++];
      layout[j] = {own, true};
      continue;
    }
    bool translates = joint.parent < 0, rotates = !IsIdentity(joint.rest.rotation) ||
                                                  !IsIdentity(joint.pre_rotation * joint.post_rotation);
    for (const ChannelType t : own) {
      translates = translates || IsTranslation(t);
      rotates = rotates || IsEuler(t) || IsQuaternion(t);
    }
    JointLayout l;
    if (translates) l.channels = {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ};
    if (rotates) {
      for (const int axis : RotationOrderAxes(joint.rotation_order))
        l.channels.push_back(static_cast<ChannelType>(static_cast<int>(ChannelType::kEulerX) + axis));
    }
    layout[j] = l;
  }
  return layout;
}

void Indent(std::string& out, int depth) { out.append(static_cast<std::size_t>(depth), '\t'); }

void AppendVector(std::string& out, const glm::vec3& v, double unit) {
  for (int a = 0; a < 3; ++a) {
    out += ' ';
    AppendExactNumber(out, v[a], unit);
  }
}

struct Hierarchy {
  std::vector<std::vector<int>> children;
  std::vector<std::vector<int>> end_sites;  // indices into skeleton.end_sites, per joint
  std::vector<std::string> names;           // as written
};

// Joint names as a BVH reader reads them back: the rest of the line, trimmed,
// a trailing '{' taken as the brace. Control characters become '_', as do
// leading and trailing spaces and a trailing '{'; a name that then repeats
// another gets "_<index>".
std::vector<std::string> BvhJointNames(const Skeleton& skeleton) {
  std::vector<std::string> names(skeleton.joints.size());
  std::unordered_set<std::string> used;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    std::string name = skeleton.joints[j].name;
    for (char& c : name)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
    for (std::size_t i = 0; i < name.size() && name[i] == ' '; ++i) name[i] = '_';
    for (std::size_t i = name.size(); i > 0 && name[i - 1] == ' '; --i) name[i - 1] = '_';
    if (name.empty() || name.back() == '{') name += '_';
    if (used.count(name)) {
      std::string unique = name + "_" + std::to_string(j);
      while (used.count(unique)) unique += "_";
      name = unique;
    }
    used.insert(name);
    names[j] = std::move(name);
  }
  return names;
}

void WriteEndSite(std::string& out, const glm::vec3& offset, int depth, double unit) {
  Indent(out, depth);
  out += "End Site\n";
  Indent(out, depth);
  out += "{\n";
  Indent(out, depth + 1);
  out += "OFFSET";
  AppendVector(out, offset, unit);
  out += "\n";
  Indent(out, depth);
  out += "}\n";
}

// The hierarchy from root `root`, depth first, with an explicit stack (no
// recursion: the depth comes from the input).
void WriteHierarchy(std::string& out, const Skeleton& skeleton, const std::vector<JointLayout>& layout, const Hierarchy& tree,
                    int root, double unit) {
  struct Item { int joint; int depth; bool closing; };
  std::vector<Item> stack{{root, 0, false}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const int j = item.joint, depth = item.depth;
    if (item.closing) {
      for (const int e : tree.end_sites[j]) WriteEndSite(out, skeleton.end_sites[e].offset, depth + 1, unit);
      Indent(out, depth);
      out += "}\n";
      continue;
    }
    const Joint& joint = skeleton.joints[j];
    Indent(out, depth);
    out += (joint.parent < 0 ? "ROOT " : "JOINT ") + tree.names[j] + "\n";
    Indent(out, depth);
    out += "{\n";
    Indent(out, depth + 1);
    out += "OFFSET";
    AppendVector(out, joint.rest.translation, unit);
    out += "\n";
    if (!layout[j].channels.empty() || joint.parent < 0) {
      Indent(out, depth + 1);
      out += "CHANNELS " + std::to_string(layout[j].channels.size());
      for (const ChannelType t : layout[j].channels) out += std::string(" ") + BvhChannelName(t);
      out += "\n";
    }
    stack.push_back({j, depth, true});
    const auto& children = tree.children[j];
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back({*it, depth + 1, false});
  }
}

}  // namespace

std::string ExportBvh(const ImportedClip& imported, const BvhExportOptions& options, std::vector<std::string>* warnings) {
  const Clip& clip = imported.clip;
  if (const std::string problem = clip.Validate(); !problem.empty()) throw Error("cannot export BVH: " + problem);
  const Skeleton& skeleton = *clip.skeleton;
  const double unit = options.unit_in_metres.value_or(imported.source.unit_in_metres);
  const std::vector<JointLayout> layout = PlanLayout(skeleton);
  Hierarchy tree;
  tree.names = BvhJointNames(skeleton);
  tree.children.resize(skeleton.joints.size());
  tree.end_sites.resize(skeleton.joints.size());
  std::vector<int> depth(skeleton.joints.size(), 0);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const int p = skeleton.joints[j].parent;
    if (p < 0) continue;
    tree.children[p].push_back(j);
    depth[j] = depth[p] + 1;
    // Deeper than any BVH reader takes (ours included), and each line indents by its depth.
    if (depth[j] > kBvhMaxDepth)
      throw Error("cannot export BVH: the hierarchy is deeper than " + std::to_string(kBvhMaxDepth) +
                  " joints at '" + ElideForMessage(skeleton.joints[j].name, 80) + "' (BVH readers, wavanim's included, refuse it; export glTF)");
  }
  for (std::size_t e = 0; e < skeleton.end_sites.size(); ++e) tree.end_sites[skeleton.end_sites[e].parent].push_back(static_cast<int>(e));
  if (warnings) {
    for (const Channel& ch : skeleton.channels) {
      if (IsScale(ch.type)) {
        warnings->push_back("BVH has no scale channels: the scale of '" + skeleton.joints[ch.joint].name + "' is dropped");
        break;
      }
    }
  }

  std::string out;
  out.reserve(static_cast<std::size_t>(clip.frame_count) * skeleton.channels.size() * 10 + 4096);
  out += "HIERARCHY\n";
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (skeleton.joints[j].parent < 0) WriteHierarchy(out, skeleton, layout, tree, j, unit);
  out += "MOTION\nFrames: " + std::to_string(clip.frame_count) + "\nFrame Time: ";
  AppendNumber(out, 1.0 / clip.sample_rate, 8);
  out += "\n";

  // The reader's conversion (import/bvh.cpp), so that AppendExactNumber round-trips.
  constexpr double kFromDegrees = std::numbers::pi / 180.0;
  std::vector<TransformT<double>> local(skeleton.joints.size());
  std::vector<glm::dvec3> previous_euler(skeleton.joints.size(), glm::dvec3(0.0));
  for (int f = 0; f < clip.frame_count; ++f) {
    ClipFrameLocalPose<double>(clip, f, local);
    bool first = true;
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      const JointLayout& l = layout[j];
      if (l.channels.empty()) continue;
      glm::dvec3 euler(0.0);
      if (!l.copy_source) {
        euler = QuatToEulerNear(skeleton.joints[j].rotation_order, local[j].rotation, previous_euler[j]);
        previous_euler[j] = euler;
      }
      for (const ChannelType t : l.channels) {
        float v;
        if (l.copy_source) {
          v = clip.value(skeleton.joint_channels(j)[static_cast<int>(t)], f);
        } else if (IsTranslation(t)) {
          v = static_cast<float>(local[j].translation[ChannelComponent(t)]);
        } else {
          v = static_cast<float>(euler[ChannelComponent(t)]);
        }
        if (!first) out += ' ';
        first = false;
        AppendExactNumber(out, v, IsTranslation(t) ? unit : kFromDegrees);
      }
    }
    out += "\n";
  }
  return out;
}

void ExportBvhFile(const ImportedClip& clip, const std::string& path, const BvhExportOptions& options,
                   std::vector<std::string>* warnings) {
  WriteFileAtomically(path, ExportBvh(clip, options, warnings));
}

}  // namespace wavanim
