// `wavanim export` (a .wclip back to BVH / glTF), `wavanim eval` (the
// metrics of a .wclip against its original) and `wavanim sample` (joint
// positions as the runtime samples them).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/crowd_sampler.h"
#include "wavanim/bake/wclip_sampler.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim::cli {

int Export(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert("output");
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim export IN.wclip -o OUT.bvh|OUT.glb|OUT.gltf [--skeleton-from FILE] [import options]\n\n"
                "Decodes a whole wavelet clip (foot corrections applied) and writes it: BVH with the source's hierarchy,\n"
                "channel order and length unit, so it compares line by line with the original file.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected one .wclip file");
  const auto output = args.value("output");
  if (!output) throw UsageError("-o OUT is required");
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  for (const std::string& w : ExportClip(clip, *output)) std::fprintf(stderr, "wavanim export: warning: %s\n", w.c_str());
  return 0;
}

int Eval(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert("shell");
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim eval ORIGINAL IN.wclip [--shell CM] [import options]\n\n"
                "The metrics of a wavelet clip against its original, as JSON: sizes and ratio, e_p, max joint error,\n"
                "max virtual-vertex error (shell --shell, default 3 cm) and footskate on contact frames (cm).\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 2) throw UsageError("expected ORIGINAL and IN.wclip");
  const ImportOptions options = ImportOptionsFrom(args);
  const ImportedClip original = ImportClip(args.positional()[0], options);
  const ImportedClip decoded = ImportClip(args.positional()[1], options);
  ErrorMetricsOptions metric_options;
  metric_options.shell_distance_cm = args.number("shell", 3.0);
  if (!args.value("shell") && !original.source.acl_vertex_distance_cm.empty()) metric_options.per_joint_shell_cm = original.source.acl_vertex_distance_cm;
  const ErrorReport r = MeasureError(original.clip, decoded.clip, metric_options);
  const FootContactReport feet = MeasureFootContact(original.clip, decoded.clip, DetectFeet(*original.clip.skeleton));
  const double bytes = static_cast<double>(std::filesystem::file_size(args.positional()[1]));
  nlohmann::ordered_json j;
  j["original"] = original.source.path;
  j["clip"] = decoded.source.path;
  j["frames"] = r.frames;
  j["channels"] = original.clip.channel_count();
  j["raw_bytes"] = RawClipBytes(original.clip);
  j["compressed_bytes"] = bytes;
  j["ratio"] = RawClipBytes(original.clip) / bytes;
  j["ep_cm"] = r.positional_distortion_cm;
  j["max_joint_error_cm"] = r.max_joint_error_cm;
  j["max_vv_error_cm"] = r.max_virtual_vertex_error_cm;
  j["shell_distance_cm"] = metric_options.shell_distance_cm;
  j["foot_contact_frames"] = feet.contact_frames;
  j["foot_contact_error_cm"] = feet.mean_error_cm;
  j["foot_contact_max_error_cm"] = feet.max_error_cm;
  std::printf("%s\n", JsonText(j).c_str());
  return 0;
}

int Sample(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"times", "count", "lod", "timing", "crowd", "frames"}, {"loop"});
  if (args.help()) {
    std::printf("usage: wavanim sample IN.wclip [--count N | --times T1,T2,...] [--lod L] [--loop]\n"
                "       wavanim sample IN.wclip --timing CALLS\n"
                "       wavanim sample IN.wclip --crowd N [--frames F]\n\n"
                "Samples a wavelet clip with the runtime (SamplingJob, then model space) and prints the joints' model-space\n"
                "positions (metres) as JSON: {\"clip\", \"joints\", \"times\", \"positions\": [time][joint][xyz]}.\n"
                "--count N: N times evenly over the clip (default 20); --times: the given seconds; --lod: the level of\n"
                "detail (0 = full); --loop: times wrap around the clip.\n"
                "--timing CALLS: instead, the cost of one sampled pose (ns) over CALLS calls of forward playback at 60 Hz\n"
                "and CALLS at random times, as JSON (the viewer measures its WebAssembly build with the same code).\n"
                "--crowd N: instead, N characters at their own phases sampled and put in model space for F frames at 60 Hz\n"
                "(default 60): the median cost per character per frame, as the viewer's crowd measures it.\n");
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected one .wclip file");
  const std::string& path = args.positional()[0];
  WclipSampler sampler;
  sampler.LoadFile(path);
  if (args.value("timing")) {
    const int calls = args.integer("timing", 0, 1, 100000000);
    const WclipSampler::SamplingCost cost = sampler.MeasureSamplingCost(calls);
    nlohmann::ordered_json j;
    j["clip"] = path;
    j["calls"] = calls;
    j["forward_ns"] = cost.forward_ns;
    j["random_ns"] = cost.random_ns;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  if (args.value("crowd")) {
    const int characters = args.integer("crowd", 0, 1, 100000), frames = args.integer("frames", 60, 1, 100000);
    CrowdSampler crowd;
    std::vector<double> sample_us, model_us;
    for (int f = 0; f < frames; ++f) {
      const CrowdSampler::Cost cost = crowd.Run(sampler, characters, f / 60.0, 0);
      sample_us.push_back(1000.0 * cost.sample_ms / characters);
      model_us.push_back(1000.0 * cost.model_ms / characters);
    }
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    nlohmann::ordered_json j;
    j["clip"] = path;
    j["characters"] = characters;
    j["frames"] = frames;
    j["sample_us_per_character"] = median(sample_us);
    j["model_us_per_character"] = median(model_us);
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::vector<double> times;
  if (const auto list = args.value("times")) {
    std::size_t begin = 0;
    while (begin <= list->size()) {
      const std::size_t end = std::min(list->find(',', begin), list->size());
      const auto t = ParseFiniteDouble(std::string_view(*list).substr(begin, end - begin));
      if (!t) throw UsageError("--times: '" + list->substr(begin, end - begin) + "' is not a number of seconds");
      times.push_back(*t);
      begin = end + 1;
    }
  } else {
    const int count = args.integer("count", 20, 1, 100000);
    const double duration = sampler.clip().duration();
    for (int i = 0; i < count; ++i) times.push_back(count > 1 ? duration * i / (count - 1) : 0.0);
  }
  const int lod = args.integer("lod", 0, 0, sampler.clip().detail_levels());
  const int n = sampler.skeleton().joint_count();
  nlohmann::ordered_json j;
  j["clip"] = path;
  j["joints"] = nlohmann::json::array();
  for (const Joint& joint : sampler.skeleton().joints) j["joints"].push_back(joint.name);
  j["times"] = times;
  j["positions"] = nlohmann::json::array();
  std::vector<float> xyz(3 * static_cast<std::size_t>(n));
  for (const double t : times) {
    sampler.SamplePositions(static_cast<float>(t), args.flag("loop"), lod, xyz);
    nlohmann::ordered_json pose = nlohmann::ordered_json::array();
    for (int k = 0; k < n; ++k) pose.push_back({xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]});
    j["positions"].push_back(std::move(pose));
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace wavanim::cli
