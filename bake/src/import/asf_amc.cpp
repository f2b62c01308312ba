#include "wavanim/bake/import/asf_amc.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <strings.h>

#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {

// Frame numbers beyond this are refused (CMU's run to a few thousand; the
// runtime's frame count is at most 2^24).
constexpr long long kMaxAmcFrameNumber = 2147483647;

struct AsfDof {
  ChannelType type;
  bool has_limits = false;
  double lower = 0, upper = 0;  // ASF units (degrees or radians; lengths)
};

struct AsfBone {
  std::string name;
  int line = 0;
  glm::dvec3 direction{0.0};
  double length = 0.0;
  glm::dvec3 axis_angles{0.0};
  RotationOrder axis_order = RotationOrder::ZYX;  // ASF "XYZ"
  std::vector<AsfDof> dofs;
  std::vector<int> children;  // bone indices
};

struct AsfSkeleton {
  double length_unit = 1.0;   // ASF `:units length` L: 1 unit = 1/L inch
  bool degrees = true;
  AsfBone root;               // name "root"
  glm::dvec3 root_position{0.0};
  std::vector<AsfBone> bones;
  std::vector<int> root_children;
};

// ASF "XYZ" lists rotations innermost first; our orders are outermost first.
std::optional<RotationOrder> ParseAsfOrder(std::string_view text) {
  if (text.size() != 3) return std::nullopt;
  std::string reversed{text.rbegin(), text.rend()};
  return ParseRotationOrder(reversed);
}

bool IsSectionKeyword(std::string_view t) { return !t.empty() && t.front() == ':'; }

// Parses one number of a `limits` pair, which ASF writes as "(-160.0", "20.0)",
// "(-inf", "inf)" or with spaces around the parentheses.
class AsfReader {
 public:
  AsfReader(std::string_view text, const std::string& file, const InputLimits& limits) : scan_(text, file), limits_(limits) {}

  AsfSkeleton Read() {
    AsfSkeleton s;
    s.root.name = "root";
    bool have_hierarchy = false, have_root = false;
    std::map<std::string, int> bone_index;
    for (;;) {
      const auto t = scan_.Next();
      if (t.text.empty()) break;
      if (t.text.front() == '#') {  // comment line
        scan_.RestOfLine();
        continue;
      }
      if (t.text == ":version" || t.text == ":name") {
        scan_.RestOfLine();
      } else if (t.text == ":units") {
        while (!scan_.AtEnd() && !IsSectionKeyword(scan_.Peek().text)) {
          const auto key = scan_.Next();
          const auto value = scan_.Next();
          if (key.text == "length") {
            const auto v = ParseFiniteDouble(value.text);
            if (!v || *v <= 0) scan_.Fail(value.line, "`length` unit must be a positive number");
            s.length_unit = *v;
          } else if (key.text == "angle") {
            if (::strcasecmp(std::string(value.text).c_str(), "deg") == 0) s.degrees = true;
            else if (::strcasecmp(std::string(value.text).c_str(), "rad") == 0) s.degrees = false;
            else scan_.Fail(value.line, "angle unit must be deg or rad, found '" + std::string(value.text) + "'");
          }  // mass and others: not needed
        }
      } else if (t.text == ":documentation") {
        while (!scan_.AtEnd() && !IsSectionKeyword(scan_.Peek().text)) scan_.Next();
      } else if (t.text == ":root") {
        have_root = true;
        ReadRoot(s);
      } else if (t.text == ":bonedata") {
        while (scan_.Peek().text == "begin") {
          scan_.Next();
          AsfBone bone = ReadBone(s.degrees);
          CheckJointCount(static_cast<long long>(s.bones.size()) + 2, limits_, scan_.file_name(), std::to_string(bone.line));
          if (bone.name == "root" || bone_index.count(bone.name)) scan_.Fail(bone.line, "duplicate bone name '" + bone.name + "'");
          bone_index[bone.name] = static_cast<int>(s.bones.size());
          s.bones.push_back(std::move(bone));
        }
      } else if (t.text == ":hierarchy") {
        if (have_hierarchy) scan_.Fail(t.line, "second :hierarchy section");
        have_hierarchy = true;
        ReadHierarchy(s, bone_index);
      } else if (IsSectionKeyword(t.text)) {
        // Unknown sections (e.g. :skin): skip their content.
        while (!scan_.AtEnd() && !IsSectionKeyword(scan_.Peek().text)) scan_.Next();
      } else {
        scan_.Fail(t.line, "expected a section keyword (:units, :root, :bonedata, :hierarchy), found '" +
                               std::string(t.text.substr(0, 40)) + "'");
      }
    }
    if (!have_root) scan_.Fail(scan_.line(), "no :root section: not an ASF skeleton");
    if (s.bones.empty()) scan_.Fail(scan_.line(), "no bones in :bonedata: not an ASF skeleton");
    if (!have_hierarchy) scan_.Fail(scan_.line(), "missing :hierarchy section");
    CheckConnected(s);
    return s;
  }

  const std::string& file() const { return scan_.file_name(); }

 private:
  void ReadRoot(AsfSkeleton& s) {
    s.root.line = scan_.line();
    while (!scan_.AtEnd() && !IsSectionKeyword(scan_.Peek().text)) {
      const auto key = scan_.Next();
      if (key.text == "order") {
        while (scan_.MoreOnLine()) {
          const auto d = scan_.Next();
          const auto type = ParseDof(d.text, /*root=*/true);
          if (!type) scan_.Fail(d.line, "root order: unknown channel '" + std::string(d.text) + "'");
          s.root.dofs.push_back({*type});
        }
      } else if (key.text == "axis") {
        const auto order = scan_.Next();
        const auto parsed = ParseAsfOrder(order.text);
        if (!parsed) scan_.Fail(order.line, "root axis must be a rotation order like XYZ");
        s.root.axis_order = *parsed;
      } else if (key.text == "position") {
        for (int a = 0; a < 3; ++a) s.root_position[a] = scan_.ExpectNumber("a root position value");
      } else if (key.text == "orientation") {
        for (int a = 0; a < 3; ++a) s.root.axis_angles[a] = ToRadians(scan_.ExpectNumber("a root orientation value"), s.degrees);
      } else {
        scan_.Fail(key.line, "unknown :root key '" + std::string(key.text) + "'");
      }
    }
  }

  static double ToRadians(double v, bool degrees) { return degrees ? v * std::numbers::pi / 180.0 : v; }

  static std::optional<ChannelType> ParseDof(std::string_view d, bool root) {
    const std::string lower = [&] {
      std::string r(d);
      for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return r;
    }();
    if (lower == "rx") return ChannelType::kEulerX;
    if (lower == "ry") return ChannelType::kEulerY;
    if (lower == "rz") return ChannelType::kEulerZ;
    if (root && lower == "tx") return ChannelType::kTranslationX;
    if (root && lower == "ty") return ChannelType::kTranslationY;
    if (root && lower == "tz") return ChannelType::kTranslationZ;
    return std::nullopt;
  }

  double LimitNumber() {
    auto t = scan_.Next();
    std::string_view text = t.text;
    if (text == "(") text = (t = scan_.Next()).text;
    while (!text.empty() && text.front() == '(') text.remove_prefix(1);
    bool closes = false;
    while (!text.empty() && text.back() == ')') text.remove_suffix(1), closes = true;
    if (!closes && scan_.Peek().text == ")") scan_.Next();
    if (text == "inf" || text == "+inf") return std::numeric_limits<double>::infinity();
    if (text == "-inf") return -std::numeric_limits<double>::infinity();
    const auto v = ParseFiniteDouble(text);
    if (!v) scan_.Fail(t.line, "expected a limit value, found '" + std::string(t.text) + "'");
    return *v;
  }

  AsfBone ReadBone(bool degrees) {
    AsfBone bone;
    bone.line = scan_.line();
    bool have_name = false;
    for (;;) {
      const auto key = scan_.Next();
      if (key.text.empty()) scan_.Fail(key.line, "file ends inside a bone (missing 'end')");
      if (key.text == "end") break;
      if (key.text == "id") {
        scan_.Next();
      } else if (key.text == "name") {
        const auto n = scan_.Next();
        bone.name = std::string(n.text);
        bone.line = n.line;
        have_name = !bone.name.empty();
      } else if (key.text == "direction") {
        for (int a = 0; a < 3; ++a) bone.direction[a] = scan_.ExpectNumber("a direction value");
      } else if (key.text == "length") {
        bone.length = scan_.ExpectNumber("the bone length");
        if (bone.length < 0) scan_.Fail(key.line, "negative bone length");
      } else if (key.text == "axis") {
        for (int a = 0; a < 3; ++a) bone.axis_angles[a] = ToRadians(scan_.ExpectNumber("an axis angle"), degrees);
        const auto order = scan_.Next();
        const auto parsed = ParseAsfOrder(order.text);
        if (!parsed) scan_.Fail(order.line, "axis order must be like XYZ, found '" + std::string(order.text) + "'");
        bone.axis_order = *parsed;
      } else if (key.text == "dof") {
        while (scan_.MoreOnLine()) {
          const auto d = scan_.Next();
          const auto type = ParseDof(d.text, /*root=*/false);
          if (!type)
            scan_.Fail(d.line, "bone '" + bone.name + "': dof '" + std::string(d.text) +
                                   "' is not supported (rotational dofs rx, ry, rz only)");
          for (const AsfDof& other : bone.dofs)
            if (other.type == *type) scan_.Fail(d.line, "bone '" + bone.name + "' lists dof " + std::string(d.text) + " twice");
          bone.dofs.push_back({*type});
        }
      } else if (key.text == "limits") {
        for (AsfDof& dof : bone.dofs) {
          const double lo = LimitNumber(), hi = LimitNumber();
          if (lo > hi) scan_.Fail(key.line, "bone '" + bone.name + "': lower limit above upper limit");
          if (std::isfinite(lo) && std::isfinite(hi)) {
            dof.has_limits = true;
            dof.lower = ToRadians(lo, degrees);
            dof.upper = ToRadians(hi, degrees);
          }
        }
      } else if (key.text == "bodymass" || key.text == "cofmass") {
        scan_.Next();
      } else {
        scan_.Fail(key.line, "unknown bone key '" + std::string(key.text) + "'");
      }
    }
    if (!have_name) scan_.Fail(bone.line, "bone without a name");
    return bone;
  }

  void ReadHierarchy(AsfSkeleton& s, const std::map<std::string, int>& bone_index) {
    scan_.Expect("begin");
    std::vector<char> has_parent(s.bones.size(), 0);
    for (;;) {
      const auto line = scan_.RestOfLine();
      if (line.text.empty()) {
        if (scan_.AtEnd()) scan_.Fail(line.line, "file ends inside :hierarchy (missing 'end')");
        continue;
      }
      if (line.text == "end") break;
      TextScanner words(line.text, scan_.file_name());
      const std::string parent(words.Next().text);
      const bool parent_is_root = parent == "root";
      const auto parent_it = bone_index.find(parent);
      if (!parent_is_root && parent_it == bone_index.end()) scan_.Fail(line.line, "unknown bone '" + parent + "'");
      for (auto child = words.Next(); !child.text.empty(); child = words.Next()) {
        const auto it = bone_index.find(std::string(child.text));
        if (it == bone_index.end()) scan_.Fail(line.line, "unknown bone '" + std::string(child.text) + "'");
        if (has_parent[it->second]) scan_.Fail(line.line, "bone '" + std::string(child.text) + "' has two parents");
        if (!parent_is_root && it->second == parent_it->second) scan_.Fail(line.line, "bone is its own child");
        has_parent[it->second] = 1;
        (parent_is_root ? s.root_children : s.bones[parent_it->second].children).push_back(it->second);
      }
    }
  }

  // Every bone reachable from the root, and no cycle: checked once the whole
  // file is read, since a :bonedata section may follow the :hierarchy.
  void CheckConnected(const AsfSkeleton& s) {
    std::vector<char> seen(s.bones.size(), 0);
    std::vector<int> stack(s.root_children.begin(), s.root_children.end());
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      seen[b] = 1;
      for (const int c : s.bones[b].children) stack.push_back(c);
    }
    for (std::size_t b = 0; b < s.bones.size(); ++b)
      if (!seen[b]) scan_.Fail(s.bones[b].line, "bone '" + s.bones[b].name + "' is not connected to the root");
  }

  TextScanner scan_;
  const InputLimits& limits_;
};

glm::quat AxisFrame(const AsfBone& bone) { return glm::quat(EulerToQuat<double>(bone.axis_order, bone.axis_angles)); }

// The joint-centric skeleton: the root joint and one joint per bone, in
// depth-first order. `bone_joint[b]` is bone b's joint.
struct BuiltSkeleton {
  std::shared_ptr<Skeleton> skeleton;
  std::vector<int> bone_joint;
  int root_first_channel = 0;
  std::vector<int> bone_first_channel;
  double metres_per_unit = 0.0;
};

BuiltSkeleton BuildSkeleton(const AsfSkeleton& asf, const std::string& file) {
  BuiltSkeleton out;
  out.skeleton = std::make_shared<Skeleton>();
  Skeleton& sk = *out.skeleton;
  out.metres_per_unit = 0.0254 / asf.length_unit;
  const double unit = out.metres_per_unit;
  out.bone_joint.assign(asf.bones.size(), -1);
  out.bone_first_channel.assign(asf.bones.size(), -1);

  auto add_dofs = [&](int joint, const AsfBone& bone) {
    std::vector<int> innermost_first;
    for (const AsfDof& dof : bone.dofs) {
      Channel ch;
      ch.joint = joint;
      ch.type = dof.type;
      if (dof.has_limits) {
        ch.has_limits = true;
        ch.lower = static_cast<float>(dof.lower);
        ch.upper = static_cast<float>(dof.upper);
      }
      sk.channels.push_back(ch);
      if (IsEuler(dof.type)) innermost_first.push_back(ChannelComponent(dof.type));
    }
    for (int a = 0; a < 3; ++a)
      if (std::find(innermost_first.begin(), innermost_first.end(), a) == innermost_first.end()) innermost_first.push_back(a);
    sk.joints[joint].rotation_order = RotationOrderFromAxes(innermost_first[2], innermost_first[1], innermost_first[0]);
  };

  Joint root;
  root.name = "root";
  root.parent = -1;
  root.rest.translation = glm::vec3(asf.root_position * unit);
  root.pre_rotation = AxisFrame(asf.root);
  root.post_rotation = glm::inverse(root.pre_rotation);
  sk.joints.push_back(root);
  out.root_first_channel = 0;
  add_dofs(0, asf.root);

  // Depth-first: (bone, parent joint, offset of the bone's start from the parent joint).
  struct Item { int bone; int parent; glm::dvec3 offset; };
  std::vector<Item> stack;
  for (auto it = asf.root_children.rbegin(); it != asf.root_children.rend(); ++it) stack.push_back({*it, 0, glm::dvec3(0.0)});
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const AsfBone& bone = asf.bones[item.bone];
    Joint joint;
    joint.name = bone.name;
    joint.parent = item.parent;
    joint.rest.translation = glm::vec3(item.offset * unit);
    joint.pre_rotation = AxisFrame(bone);
    joint.post_rotation = glm::inverse(joint.pre_rotation);
    const int index = sk.joint_count();
    sk.joints.push_back(joint);
    out.bone_joint[item.bone] = index;
    out.bone_first_channel[item.bone] = sk.channel_count();
    add_dofs(index, bone);
    const double dir_length = glm::length(bone.direction);
    const glm::dvec3 vector = dir_length > 0 ? bone.direction * (bone.length / dir_length) : glm::dvec3(0.0);
    if (bone.children.empty()) sk.end_sites.push_back({index, glm::vec3(vector * unit)});
    for (auto it = bone.children.rbegin(); it != bone.children.rend(); ++it) stack.push_back({*it, index, vector});
  }
  if (const std::string problem = sk.Finalize(); !problem.empty()) throw ImportError(file, "", problem);
  return out;
}

ImportedClip MakeResult(const BuiltSkeleton& built, const std::string& path, const AsfSkeleton& asf) {
  ImportedClip result;
  result.source.format = SourceFormat::kAsfAmc;
  result.source.path = path;
  result.source.unit_in_metres = built.metres_per_unit;
  result.source.unit_name = "asf-unit";
  char reason[96];
  std::snprintf(reason, sizeof reason, "stated in the ASF (:units length %g: 1 unit = 1/%g inch)", asf.length_unit, asf.length_unit);
  result.source.unit_reason = reason;
  result.clip.skeleton = built.skeleton;
  return result;
}

}  // namespace

ImportedClip ImportAsf(std::string_view asf_text, const std::string& asf_name, const ImportOptions& options) {
  const AsfSkeleton asf = AsfReader(asf_text, asf_name, options.limits).Read();
  const BuiltSkeleton built = BuildSkeleton(asf, asf_name);
  ImportedClip result = MakeResult(built, asf_name, asf);
  result.clip.sample_rate = 120.0;
  result.clip.Allocate(1);
  for (int c = 0; c < built.skeleton->channel_count(); ++c)
    if (IsTranslation(built.skeleton->channels[c].type))
      result.clip.channel(c)[0] = built.skeleton->joints[0].rest.translation[ChannelComponent(built.skeleton->channels[c].type)];
  return result;
}

ImportedClip ImportAsfAmc(std::string_view asf_text, const std::string& asf_name, std::string_view amc_text,
                          const std::string& amc_name, const ImportOptions& options) {
  const AsfSkeleton asf = AsfReader(asf_text, asf_name, options.limits).Read();
  const BuiltSkeleton built = BuildSkeleton(asf, asf_name);
  const Skeleton& sk = *built.skeleton;
  std::map<std::string, std::pair<int, int>, std::less<>> bone_channels;  // name -> (first channel, count)
  bone_channels["root"] = {0, static_cast<int>(asf.root.dofs.size())};
  for (std::size_t b = 0; b < asf.bones.size(); ++b)
    bone_channels[asf.bones[b].name] = {built.bone_first_channel[b], static_cast<int>(asf.bones[b].dofs.size())};

  TextScanner scan(amc_text, amc_name);
  bool degrees = asf.degrees;
  // Header: comment lines and ":FULLY-SPECIFIED", ":DEGREES", ":RADIANS".
  while (!scan.AtEnd()) {
    const auto t = scan.Peek();
    if (t.text.front() == '#') {
      scan.RestOfLine();
    } else if (t.text.front() == ':') {
      if (::strcasecmp(std::string(t.text).c_str(), ":DEGREES") == 0) degrees = true;
      if (::strcasecmp(std::string(t.text).c_str(), ":RADIANS") == 0) degrees = false;
      scan.RestOfLine();
    } else {
      break;
    }
  }
  const std::size_t channels = sk.channels.size();
  const double angle_scale = degrees ? std::numbers::pi / 180.0 : 1.0;
  std::vector<float> current(channels, 0.0f);
  for (int c = 0; c < static_cast<int>(channels); ++c)  // root translation defaults to the ASF position
    if (IsTranslation(sk.channels[c].type)) current[c] = sk.joints[0].rest.translation[ChannelComponent(sk.channels[c].type)];
  std::vector<float> frames;  // frame-major while reading
  long long expected_number = -1;
  int frame_count = 0;
  while (!scan.AtEnd()) {
    const auto number_token = scan.Next();
    const auto number = ParseInteger(number_token.text);
    if (!number) scan.Fail(number_token.line, "expected a frame number, found '" + std::string(number_token.text.substr(0, 40)) + "'");
    // Bounded so that the next expected number cannot overflow (a fuzzer's find).
    if (*number < 0 || *number > kMaxAmcFrameNumber)
      scan.Fail(number_token.line, "frame number " + std::to_string(*number) + " is out of range (0 to " + std::to_string(kMaxAmcFrameNumber) + ")");
    if (expected_number >= 0 && *number != expected_number)
      scan.Fail(number_token.line, "frame " + std::to_string(*number) + " follows frame " + std::to_string(expected_number - 1));
    expected_number = *number + 1;
    if (scan.MoreOnLine()) scan.Fail(number_token.line, "unexpected text after the frame number");
    while (!scan.AtEnd() && !ParseInteger(scan.Peek().text)) {
      const auto name = scan.Next();
      const auto it = bone_channels.find(name.text);
      if (it == bone_channels.end()) scan.Fail(name.line, "unknown bone '" + std::string(name.text.substr(0, 40)) + "' (not in " + asf_name + ")");
      const auto [first, count] = it->second;
      for (int k = 0; k < count; ++k) {
        if (!scan.MoreOnLine())
          scan.Fail(name.line, "bone '" + it->first + "' needs " + std::to_string(count) + " values, found " + std::to_string(k));
        const auto v = scan.Next();
        const auto parsed = ParseFiniteDouble(v.text);
        if (!parsed) scan.Fail(v.line, "bone '" + it->first + "': expected a finite number, found '" + std::string(v.text.substr(0, 40)) + "'");
        const ChannelType type = sk.channels[first + k].type;
        const double value = *parsed * (IsTranslation(type) ? built.metres_per_unit : angle_scale);
        if (!(std::abs(value) <= 3.0e38)) scan.Fail(v.line, "bone '" + it->first + "': value " + std::string(v.text.substr(0, 40)) + " out of range");
        current[first + k] = static_cast<float>(value);
      }
      if (scan.MoreOnLine())
        scan.Fail(name.line, "bone '" + it->first + "' has more than " + std::to_string(count) + " values");
    }
    // Checked before storing: a frame may list no bones (they hold their
    // values), so a few bytes of frame numbers must not become gigabytes.
    CheckFrameCount(frame_count + 1, static_cast<long long>(channels), options.limits, amc_name,
                    std::to_string(number_token.line));
    frames.insert(frames.end(), current.begin(), current.end());
    ++frame_count;
  }
  if (frame_count == 0) throw ImportError(amc_name, "", "no frames");

  ImportedClip result = MakeResult(built, amc_name, asf);
  result.clip.sample_rate = options.amc_sample_rate;
  if (const std::string problem = SampleRateProblem(options.amc_sample_rate); !problem.empty())
    throw ImportError(amc_name, "", "--amc-fps: " + problem);
  result.clip.Allocate(frame_count);
  for (int f = 0; f < frame_count; ++f)
    for (std::size_t c = 0; c < channels; ++c) result.clip.channel(static_cast<int>(c))[f] = frames[f * channels + c];
  return result;
}

std::string FindAsfFor(const std::string& amc_path, const ImportOptions& options) {
  if (!options.asf_path.empty()) return options.asf_path;
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  const fs::path folder = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
  const std::string stem = amc.stem().string();
  const auto underscore = stem.find('_');
  if (underscore != std::string::npos) {
    const fs::path candidate = folder / (stem.substr(0, underscore) + ".asf");
    if (fs::exists(candidate)) return candidate.string();
  }
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".asf") found.push_back(entry.path());
  }
  if (found.size() == 1) return found[0].string();
  throw ImportError(amc_path, "", "cannot find its ASF skeleton (no " +
                                      (underscore != std::string::npos ? stem.substr(0, underscore) + ".asf" : std::string("SS.asf")) +
                                      (found.empty() ? " and no .asf" : " and several .asf files") + " in the folder): pass --asf PATH");
}

ImportedClip ImportAmcFile(const std::string& amc_path, const ImportOptions& options) {
  const std::string asf_path = FindAsfFor(amc_path, options);
  const std::string asf = ReadFileBytes(asf_path, options.limits.max_file_bytes);
  const std::string amc = ReadFileBytes(amc_path, options.limits.max_file_bytes);
  return ImportAsfAmc(asf, asf_path, amc, amc_path, options);
}

ImportedClip ImportAsfFile(const std::string& asf_path, const ImportOptions& options) {
  return ImportAsf(ReadFileBytes(asf_path, options.limits.max_file_bytes), asf_path, options);
}

}  // namespace wavanim
