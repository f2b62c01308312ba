#include "wavanim/bake/import/bvh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <strings.h>
#include <unordered_set>

#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/bake/unit_guess.h"

namespace wavanim {

namespace {

constexpr int kMaxDepth = kBvhMaxDepth;  // deeper nesting is not a skeleton but a hostile file

bool EqualsNoCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && ::strncasecmp(a.data(), b.data(), a.size()) == 0;
}

std::optional<ChannelType> ParseBvhChannel(std::string_view name) {
  static const std::pair<std::string_view, ChannelType> kNames[] = {
      {"Xposition", ChannelType::kTranslationX}, {"Yposition", ChannelType::kTranslationY},
      {"Zposition", ChannelType::kTranslationZ}, {"Xrotation", ChannelType::kEulerX},
      {"Yrotation", ChannelType::kEulerY},       {"Zrotation", ChannelType::kEulerZ}};
  for (const auto& [n, t] : kNames)
    if (EqualsNoCase(n, name)) return t;
  return std::nullopt;
}

class BvhReader {
 public:
  BvhReader(std::string_view text, const std::string& file, const ImportOptions& options)
      : scan_(text, file), options_(options), skeleton_(std::make_shared<Skeleton>()) {}

  ImportedClip Read() {
    scan_.Expect("HIERARCHY");
    for (;;) {
      const auto t = scan_.Peek();
      if (t.text == "ROOT") {
        scan_.Next();
        ReadJoint(-1);
      } else {
        break;
      }
    }
    if (skeleton_->joints.empty()) scan_.Fail(scan_.Peek().line, "expected 'ROOT'");
    const auto motion = scan_.Next();
    if (motion.text != "MOTION")
      scan_.Fail(motion.line, "expected 'MOTION' or 'ROOT', found " + Describe(motion.text));
    scan_.Expect("Frames:");
    const long long frames = scan_.ExpectInteger("the frame count");
    const auto frame_kw = scan_.Expect("Frame");
    scan_.Expect("Time:");
    const double frame_time = scan_.ExpectNumber("the frame time");
    if (frames < 1) scan_.Fail(frame_kw.line - 1, "the clip has no frames (Frames: " + std::to_string(frames) + ")");
    if (!(frame_time > 0.0)) scan_.Fail(frame_kw.line, "Frame Time must be positive");
    if (const std::string problem = SampleRateProblem(1.0 / frame_time); !problem.empty())
      scan_.Fail(frame_kw.line, "Frame Time: " + problem);
    CheckFrameCount(frames, static_cast<long long>(skeleton_->channels.size()), options_.limits, scan_.file_name(),
                    std::to_string(frame_kw.line - 1));

    if (const std::string problem = skeleton_->Finalize(); !problem.empty())
      throw ImportError(scan_.file_name(), "", problem);
    const std::size_t channels = skeleton_->channels.size();
    // Every value takes at least two bytes (a digit and a separator): refuse
    // frame counts the file cannot hold before allocating for them.
    if (channels > 0 && static_cast<unsigned long long>(frames) > text_size_hint() / (2 * channels) + 1)
      scan_.Fail(frame_kw.line - 1, "Frames: " + std::to_string(frames) + " is more than the file can hold");

    ImportedClip result;
    result.source.format = SourceFormat::kBvh;
    result.source.path = scan_.file_name();
    // The unit: given, or guessed from the rest pose (still in file units).
    if (options_.unit_in_metres) {
      result.source.unit_in_metres = *options_.unit_in_metres;
      result.source.unit_name = options_.unit_name.empty() ? "custom" : options_.unit_name;
      result.source.unit_reason = "given (--unit)";
    } else {
      const UnitGuess guess = GuessUnitFromRestPose(*skeleton_);
      result.source.unit_in_metres = guess.unit_in_metres;
      result.source.unit_name = guess.unit_name;
      result.source.unit_reason = guess.reason;
    }
    const double unit = result.source.unit_in_metres;
    // Offsets were kept in double so that each is rounded to float once, as
    // float(value * unit), the rounding the BVH writer inverts exactly.
    for (int j = 0; j < skeleton_->joint_count(); ++j) skeleton_->joints[j].rest.translation = glm::vec3(joint_offsets_[j] * unit);
    for (std::size_t e = 0; e < site_offsets_.size(); ++e) skeleton_->end_sites[e].offset = glm::vec3(site_offsets_[e] * unit);
    if (const std::string problem = skeleton_->Finalize(); !problem.empty())  // offsets beyond float range
      throw ImportError(scan_.file_name(), "", problem);

    Clip& clip = result.clip;
    clip.skeleton = skeleton_;
    clip.sample_rate = 1.0 / frame_time;
    clip.Allocate(static_cast<int>(frames));
    constexpr double kDegrees = std::numbers::pi / 180.0;
    for (long long f = 0; f < frames; ++f) {
      for (std::size_t c = 0; c < channels; ++c) {
        const auto t = scan_.Next();
        if (t.text.empty())
          scan_.Fail(t.line, "file ends in frame " + std::to_string(f) + " after " + std::to_string(c) + " of " +
                                 std::to_string(channels) + " values (Frames: " + std::to_string(frames) + ")");
        const auto v = ParseFiniteDouble(t.text);
        if (!v)
          scan_.Fail(t.line, "frame " + std::to_string(f) + ", channel " + std::to_string(c) + ": expected a finite number, found '" +
                                 std::string(t.text) + "'");
        const double scale = IsTranslation(skeleton_->channels[c].type) ? unit : kDegrees;
        if (!(std::abs(*v * scale) <= 3.0e38))
          scan_.Fail(t.line, "frame " + std::to_string(f) + ", channel " + std::to_string(c) + ": value " + std::string(t.text) + " out of range");
        clip.channel(static_cast<int>(c))[f] = static_cast<float>(*v * scale);
      }
    }
    const auto extra = scan_.Next();
    if (!extra.text.empty())
      scan_.Fail(extra.line, "more values than Frames x channels (" + std::to_string(frames) + " x " +
                                 std::to_string(channels) + "), found " + Describe(extra.text));
    return result;
  }

  std::size_t text_size_hint() const { return text_size_; }
  void set_text_size(std::size_t n) { text_size_ = n; }

 private:
  static std::string Describe(std::string_view token) {
    return token.empty() ? std::string("end of file") : "'" + std::string(token.substr(0, 40)) + "'";
  }

  // A joint whose '}' has not been read yet.
  struct OpenJoint {
    int index = 0;
    bool has_offset = false, has_channels = false;
    std::vector<int> rotation_axes;  // in the order the channels list them
  };

  // After "ROOT"/"JOINT": the name and '{'; adds the joint and returns it open.
  OpenJoint BeginJoint(int parent) {
    auto name_token = scan_.RestOfLine();
    std::string name(name_token.text);
    bool opened = false;
    if (name.size() >= 1 && name.back() == '{') {  // "JOINT name {" on one line
      name.pop_back();
      while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
      opened = true;
    }
    if (name.empty()) scan_.Fail(name_token.line, "joint without a name");
    if (!names_.insert(name).second) scan_.Fail(name_token.line, "duplicate joint name '" + name + "'");
    if (!opened) scan_.Expect("{");
    const int index = skeleton_->joint_count();
    CheckJointCount(index + 1, options_.limits, scan_.file_name(), std::to_string(name_token.line));
    Joint joint;
    joint.name = name;
    joint.parent = parent;
    skeleton_->joints.push_back(joint);
    joint_offsets_.emplace_back(0.0);
    OpenJoint open;
    open.index = index;
    return open;
  }

  // A root and everything below it, up to its closing '}': OFFSET, CHANNELS,
  // JOINT, End Site. An explicit stack of open joints, not recursion, so
  // that the depth a file asks for never becomes call depth.
  void ReadJoint(int parent) {
    std::vector<OpenJoint> open;
    open.push_back(BeginJoint(parent));
    while (!open.empty()) {
      OpenJoint& current = open.back();
      const int index = current.index;
      const std::string& name = skeleton_->joints[index].name;
      const auto t = scan_.Next();
      if (t.text == "OFFSET") {
        if (current.has_offset) scan_.Fail(t.line, "second OFFSET in joint '" + name + "'");
        current.has_offset = true;
        glm::dvec3 offset;
        for (int a = 0; a < 3; ++a) offset[a] = scan_.ExpectNumber("an OFFSET value");
        joint_offsets_[index] = offset;
        skeleton_->joints[index].rest.translation = glm::vec3(offset);  // file units until the unit is known
      } else if (t.text == "CHANNELS") {
        if (current.has_channels) scan_.Fail(t.line, "second CHANNELS in joint '" + name + "'");
        current.has_channels = true;
        const long long n = scan_.ExpectInteger("the channel count");
        if (n < 0 || n > 6) scan_.Fail(t.line, "CHANNELS " + std::to_string(n) + ": a joint has 0 to 6 channels");
        const std::size_t first_of_joint = skeleton_->channels.size();
        for (long long i = 0; i < n; ++i) {
          const auto c = scan_.Next();
          const auto type = ParseBvhChannel(c.text);
          if (!type)
            scan_.Fail(c.line, "joint '" + name + "': expected " + std::to_string(n) +
                                   " channel names (Xposition ... Zrotation), found " + Describe(c.text));
          for (std::size_t e = first_of_joint; e < skeleton_->channels.size(); ++e)
            if (skeleton_->channels[e].type == *type)
              scan_.Fail(c.line, "joint '" + name + "' lists " + std::string(c.text) + " twice");
          if (IsEuler(*type)) current.rotation_axes.push_back(ChannelComponent(*type));
          skeleton_->channels.push_back({index, *type});
        }
      } else if (t.text == "JOINT") {
        if (static_cast<int>(open.size()) > kMaxDepth)
          scan_.Fail(t.line, "hierarchy nested deeper than " + std::to_string(kMaxDepth));
        open.push_back(BeginJoint(index));  // `current` is not used past this point
      } else if (t.text == "End") {
        scan_.Expect("Site");
        scan_.Expect("{");
        scan_.Expect("OFFSET");
        EndSite site;
        site.parent = index;
        glm::dvec3 offset;
        for (int a = 0; a < 3; ++a) offset[a] = scan_.ExpectNumber("an End Site OFFSET value");
        site.offset = glm::vec3(offset);
        site_offsets_.push_back(offset);
        scan_.Expect("}");
        skeleton_->end_sites.push_back(site);
      } else if (t.text == "}") {
        if (!current.has_offset) scan_.Fail(t.line, "joint '" + name + "' has no OFFSET");
        // Rotation order: the order the rotation channels are listed (outermost
        // first); missing axes go innermost, where a zero angle changes nothing.
        std::vector<int>& axes = current.rotation_axes;
        for (int a = 0; a < 3; ++a)
          if (std::find(axes.begin(), axes.end(), a) == axes.end()) axes.push_back(a);
        skeleton_->joints[index].rotation_order = RotationOrderFromAxes(axes[0], axes[1], axes[2]);
        open.pop_back();
      } else {
        scan_.Fail(t.line, "in joint '" + name + "': expected OFFSET, CHANNELS, JOINT, End Site or '}', found " +
                               Describe(t.text));
      }
    }
  }

  TextScanner scan_;
  const ImportOptions& options_;
  std::shared_ptr<Skeleton> skeleton_;
  std::size_t text_size_ = 0;
  std::vector<glm::dvec3> joint_offsets_, site_offsets_;  // file units, as read
  std::unordered_set<std::string> names_;                 // hashed: a lookup per joint stays O(1)
};

}  // namespace

ImportedClip ImportBvh(std::string_view text, const std::string& file_name, const ImportOptions& options) {
  BvhReader reader(text, file_name, options);
  reader.set_text_size(text.size());
  return reader.Read();
}

ImportedClip ImportBvhFile(const std::string& path, const ImportOptions& options) {
  const std::string text = ReadFileBytes(path, options.limits.max_file_bytes);
  return ImportBvh(text, path, options);
}

}  // namespace wavanim
