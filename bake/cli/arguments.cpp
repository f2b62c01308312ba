#include "arguments.h"

#include <cmath>

#include "wavanim/base/text_scanner.h"

namespace wavanim::cli {

Arguments::Arguments(const std::vector<std::string>& args, std::set<std::string> valued, std::set<std::string> flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a == "-o") a = "--output";
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2), inline_value;
      const auto eq = name.find('=');
      const bool has_inline = eq != std::string::npos;
      if (has_inline) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (valued.count(name)) {
        if (!has_inline) {
          if (i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value");
          inline_value = args[++i];
        }
        values_[name] = inline_value;
      } else if (flags.count(name) && !has_inline) {
        flags_set_.insert(name);
      } else {
        throw UsageError("unknown option '" + a + "'");
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::optional<std::string> Arguments::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

double Arguments::number(const std::string& name, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  const auto parsed = ParseFiniteDouble(*v);
  if (!parsed) throw UsageError("--" + name + " expects a number, got '" + *v + "'");
  return *parsed;
}

int Arguments::integer(const std::string& name, int fallback, int lo, int hi) const {
  const double v = number(name, fallback);
  if (v < lo || v > hi || v != static_cast<int>(v))
    throw UsageError("--" + name + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

const std::set<std::string> kImportOptionNames = {"unit",      "asf",        "amc-fps",    "animation",  "take",      "gltf-fps",
                                                   "skeleton-from", "max-frames", "max-joints", "max-input-mb", "allow-files-under"};

const char* kImportOptionsHelp =
    "import options:\n"
    "  --unit U         BVH length unit: m, cm, mm, in, ft, asf (1/0.45 inch) or metres per unit;\n"
    "                   default: guessed from the skeleton's height (inspect says which and why)\n"
    "  --asf PATH       the ASF skeleton of an AMC file (default: SS.asf beside SS_TT.amc)\n"
    "  --amc-fps F      AMC sample rate (default 120, CMU's capture rate)\n"
    "  --animation A    glTF animation, FBX or Collada take: name or index (default: the first;\n"
    "                   inspect lists them); --take A is the same\n"
    "  --gltf-fps F     glTF, FBX and Collada resampling rate (default: the densest key rate)\n"
    "  --skeleton-from FILE  a clip with the skeleton of a .wclip baked with --strip-skeleton\n"
    "  --max-frames N   refuse clips of more frames, also when resampling glTF (default 1000000)\n"
    "  --max-joints N   refuse skeletons of more joints (default 65536)\n"
    "  --max-input-mb N refuse input files larger than N MiB (default 512)\n"
    "  --allow-files-under DIR  let a glTF read buffers under DIR (default: only its own folder)\n";

ImportOptions ImportOptionsFrom(const Arguments& args) {
  ImportOptions options;
  if (const auto unit = args.value("unit")) {
    const auto parsed = ParseLengthUnit(*unit);
    if (!parsed) throw UsageError("--unit: unknown unit '" + *unit + "'");
    options.unit_in_metres = parsed->first;
    options.unit_name = parsed->second;
  }
  if (const auto asf = args.value("asf")) options.asf_path = *asf;
  options.amc_sample_rate = args.number("amc-fps", 120.0);
  if (!(options.amc_sample_rate > 0)) throw UsageError("--amc-fps must be positive");
  if (args.value("animation") && args.value("take")) throw UsageError("--animation and --take name the same thing: give one");
  if (const auto animation = args.value("animation")) options.gltf_animation = *animation;
  if (const auto take = args.value("take")) options.gltf_animation = *take;
  options.gltf_sample_rate = args.number("gltf-fps", 0.0);
  if (options.gltf_sample_rate < 0) throw UsageError("--gltf-fps must be positive");
  if (const auto s = args.value("skeleton-from")) options.wclip_skeleton_path = *s;
  if (const auto s = args.value("allow-files-under")) options.gltf_file_root = *s;
  auto cap = [&](const char* name, double fallback, double most) {
    const double v = args.number(name, fallback);
    if (!(v >= 1 && v <= most && v == std::floor(v)))
      throw UsageError(std::string("--") + name + " must be a whole number from 1 to " + std::to_string(static_cast<long long>(most)));
    return v;
  };
  options.limits.max_frames = static_cast<long long>(cap("max-frames", double(options.limits.max_frames), 1e9));
  options.limits.max_joints = static_cast<long long>(cap("max-joints", double(options.limits.max_joints), 1e7));
  options.limits.max_file_bytes =
      static_cast<std::uint64_t>(cap("max-input-mb", double(options.limits.max_file_bytes >> 20), 1 << 20)) << 20;
  return options;
}

}  // namespace wavanim::cli
