// `wavanim rd`: rate-distortion sweep of PCA, standard, optimized and
// optimized + foot IK over a folder of clips, as CSV and SVG plots.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include "arguments.h"
#include "commands.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/clip_signals.h"
#include "wavanim/bake/codec/paper_baseline.h"
#include "wavanim/bake/codec/pca_baseline.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/svg_plot.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim::cli {

namespace {

struct Point {
  std::string clip, method;
  double target = 0;
  double raw = 0, bytes = 0, ep = 0, vv = 0;
  bool met = false;
};

std::vector<double> ParseList(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !(v > 0)) throw UsageError("--targets: bad value '" + item + "'");
    out.push_back(v);
  }
  return out;
}

// Another codec's result on the same clips, drawn as one point beside the
// curves: "NAME=BYTES@CM" (total bytes over the inputs at an error of CM).
struct Reference {
  std::string name;
  double bytes = 0, error_cm = 0;
};

std::vector<Reference> ParseReferences(const std::string& text) {
  std::vector<Reference> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t eq = item.rfind('='), at = item.rfind('@');
    Reference r;
    char* end = nullptr;
    if (eq == std::string::npos || at == std::string::npos || at < eq || eq == 0)
      throw UsageError("--reference: expected NAME=BYTES@CM, got '" + item + "'");
    r.name = item.substr(0, eq);
    const std::string bytes = item.substr(eq + 1, at - eq - 1), error = item.substr(at + 1);
    r.bytes = std::strtod(bytes.c_str(), &end);
    if (end == bytes.c_str() || *end != '\0' || !(r.bytes > 0)) throw UsageError("--reference: bad byte count in '" + item + "'");
    r.error_cm = std::strtod(error.c_str(), &end);
    if (end == error.c_str() || *end != '\0' || !(r.error_cm > 0)) throw UsageError("--reference: bad error in '" + item + "'");
    out.push_back(r);
  }
  return out;
}

constexpr int kPaperLevels = 7;  // the paper decomposes as far as the clip allows (up to the format's 7)

const char* kMethods[] = {"pca", "paper", "standard", "optimized", "optimized+foot-ik", "paper-optimized"};

// The smallest k in [1, most] whose error meets the target (errors fall with
// k; doubling then bisection), or `most` when none does.
template <typename ErrorOf>
std::size_t FewestMeeting(std::size_t most, double target, ErrorOf error_of) {
  std::size_t lo = 0, hi = 1;
  while (hi < most && error_of(hi) > target) lo = hi, hi *= 2;
  hi = std::min(hi, most);
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (error_of(mid) > target) lo = mid;
    else hi = mid;
  }
  return hi;
}

}  // namespace

int Rd(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  for (const char* v : {"output", "targets", "metric", "threads", "reference"}) valued.insert(v);
  const Arguments args(argv, valued, {"quiet", "paper-optimized"});
  if (args.help()) {
    std::printf("usage: wavanim rd IN... -o OUTDIR [--metric vv|ep] [--targets E1,E2,...] [--threads N] [--paper-optimized]\n"
                "                  [--reference NAME=BYTES@CM,...] [import options]\n\n"
                "Rate-distortion sweep: every clip (files, or clips under folders) compressed by PCA (paper 002 §3.2),\n"
                "the paper's wavelet codec (kn/r largest coefficients, 16-bit + run-length coding, §4), our standard\n"
                "and optimized wavelet selection, and optimized + foot IK, at each target error\n"
                "(max virtual-vertex error with --metric vv, the default; e_p with --metric ep; cm; default targets\n"
                "0.01,0.02,0.05,0.1,0.2,0.5,1). Writes OUTDIR/rd.csv (clip, method, target, raw and compressed bytes,\n"
                "ratio, e_p, max vv error), OUTDIR/rd_ratio.svg (total ratio vs target) and OUTDIR/rd_ep.svg\n"
                "(total ratio vs mean e_p). PCA and the paper's codec take the fewest components / coefficients that\n"
                "meet the target. --paper-optimized adds the paper's Algorithm 1 (coefficients moved between\n"
                "signals to lower e_p) on the paper codec's coefficient count: slow, seconds per clip and target.\n"
                "--reference draws another codec's total (BYTES over all inputs at error CM, e.g. ACL's\n"
                "\"ACL 2.1=143269@0.0495\") as a point beside the curves of rd_ratio.svg and prints its ratio.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().empty()) throw UsageError("expected clips or folders");
  const auto out_dir = args.value("output");
  if (!out_dir) throw UsageError("-o OUTDIR is required");
  const std::string metric = args.value("metric").value_or("vv");
  if (metric != "vv" && metric != "ep") throw UsageError("--metric must be vv or ep");
  const std::vector<double> targets = ParseList(args.value("targets").value_or("0.01,0.02,0.05,0.1,0.2,0.5,1"));
  const std::vector<Reference> references = args.value("reference") ? ParseReferences(*args.value("reference")) : std::vector<Reference>{};
  std::vector<std::string> inputs;
  for (const std::string& p : args.positional()) {
    if (std::filesystem::is_directory(p)) {
      for (const std::filesystem::path& f : FilesUnder(p, IsClipFileName)) inputs.push_back(f.string());
    } else {
      inputs.push_back(p);
    }
  }
  const ImportOptions import_options = ImportOptionsFrom(args);
  const int threads = static_cast<int>(args.number("threads", std::max(1u, std::thread::hardware_concurrency())));
  std::vector<std::vector<Point>> per_clip(inputs.size());
  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto worker = [&]() {
    for (std::size_t i; (i = next++) < inputs.size();) {
      const ImportedClip clip = ImportClip(inputs[i], import_options);
      ErrorMetricsOptions metrics;
      if (!clip.source.acl_vertex_distance_cm.empty()) metrics.per_joint_shell_cm = clip.source.acl_vertex_distance_cm;
      const double raw = RawClipBytes(clip.clip);
      const std::vector<int> feet = DetectFeet(*clip.clip.skeleton);
      for (const double target : targets) {
        auto measure = [&](const ErrorReport& e) { return metric == "vv" ? e.max_virtual_vertex_error_cm : e.positional_distortion_cm; };
        // PCA: the fewest components that meet the target; the paper's codec: the fewest kept coefficients.
        const int pca_components = static_cast<int>(FewestMeeting(static_cast<std::size_t>(clip.clip.channel_count()), target,
                                                                  [&](std::size_t p) { return measure(PcaCompress(clip.clip, static_cast<int>(p), metrics).error); }));
        const PcaResult pca = PcaCompress(clip.clip, pca_components, metrics);
        per_clip[i].push_back({inputs[i], "pca", target, raw, static_cast<double>(pca.bytes), pca.error.positional_distortion_cm,
                               pca.error.max_virtual_vertex_error_cm, measure(pca.error) <= target});
        const std::size_t all_coefficients = static_cast<std::size_t>(clip.clip.frame_count) * SignalLayout(*clip.clip.skeleton).signals.size();
        const std::size_t kept = FewestMeeting(all_coefficients, target, [&](std::size_t k) { return measure(PaperCompress(clip.clip, k, kPaperLevels, metrics).error); });
        const PaperCodingResult paper = PaperCompress(clip.clip, kept, kPaperLevels, metrics);
        per_clip[i].push_back({inputs[i], "paper", target, raw, static_cast<double>(paper.bytes), paper.error.positional_distortion_cm,
                               paper.error.max_virtual_vertex_error_cm, measure(paper.error) <= target});
        if (args.flag("paper-optimized")) {  // Algorithm 1 on the same number of kept coefficients (seed 1)
          const PaperCodingResult optimized = PaperCompressOptimized(clip.clip, kept, kPaperLevels, metrics, 1);
          per_clip[i].push_back({inputs[i], "paper-optimized", target, raw, static_cast<double>(optimized.bytes), optimized.error.positional_distortion_cm,
                                 optimized.error.max_virtual_vertex_error_cm, measure(optimized.error) <= target});
        }
        for (int method = 2; method < 5; ++method) {
          if (method == 4 && feet.empty()) continue;
          BakeSettings s;
          s.target = metric == "vv" ? BakeTarget::kMaxVirtualVertexError : BakeTarget::kPositionalDistortion;
          s.value = target;
          s.per_joint_shell_cm = metrics.per_joint_shell_cm;
          s.selection = method == 2 ? Selection::kStandard : Selection::kOptimized;
          s.embed_skeleton = false;
          if (method == 4) s.foot_joints = feet;
          const BakeResult r = BakeWaveletClip(clip.clip, s);
          per_clip[i].push_back({inputs[i], kMethods[method], target, raw, static_cast<double>(r.bytes.size()), r.error.positional_distortion_cm,
                                 r.error.max_virtual_vertex_error_cm, r.target_met});
        }
      }
      if (!args.flag("quiet")) {
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "rd: %s done\n", inputs[i].c_str());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  std::string csv = "clip,method,target_cm,raw_bytes,compressed_bytes,ratio,ep_cm,max_vv_error_cm,target_met\n";
  std::vector<PlotSeries> by_target, by_ep;
  std::printf("%-20s %10s %12s %10s %10s %10s\n", "method", "target cm", "bytes", "ratio", "mean e_p", "max vv");
  for (const char* method : kMethods) {
    PlotSeries st{method, {}}, se{method, {}};
    for (const double target : targets) {
      double raw = 0, bytes = 0, ep = 0, vv = 0;
      int count = 0;
      for (const auto& points : per_clip)
        for (const Point& p : points)
          if (p.method == method && p.target == target) raw += p.raw, bytes += p.bytes, ep += p.ep, vv = std::max(vv, p.vv), ++count;
      if (count == 0) continue;
      st.points.emplace_back(target, raw / bytes);
      se.points.emplace_back(ep / count, raw / bytes);
      std::printf("%-20s %10.4g %12.0f %10.2f %10.4f %10.4f\n", method, target, bytes, raw / bytes, ep / count, vv);
    }
    if (!st.points.empty()) by_target.push_back(st), by_ep.push_back(se);
  }
  double total_raw = 0;
  for (const auto& points : per_clip)
    for (const Point& p : points)
      if (p.method == kMethods[0] && p.target == targets[0]) total_raw += p.raw;
  for (const Reference& r : references) {
    by_target.push_back({r.name, {{r.error_cm, total_raw / r.bytes}}});
    std::printf("%-20s %10.4g %12.0f %10.2f %10s %10.4g\n", r.name.c_str(), r.error_cm, r.bytes, total_raw / r.bytes, "-", r.error_cm);
  }
  for (const auto& points : per_clip)
    for (const Point& p : points) {
      char line[1024];
      std::snprintf(line, sizeof line, "%s,%s,%.6g,%.0f,%.0f,%.6g,%.6g,%.6g,%d\n", p.clip.c_str(), p.method.c_str(), p.target, p.raw, p.bytes,
                    p.raw / p.bytes, p.ep, p.vv, p.met ? 1 : 0);
      csv += line;
    }
  std::filesystem::create_directories(*out_dir);
  OutputSet outputs;  // the table and both figures, or none
  outputs.Add((std::filesystem::path(*out_dir) / "rd.csv").string(), csv);
  PlotOptions o;
  o.log_x = o.log_y = true;
  o.title = "Compression ratio vs target (" + std::string(metric == "vv" ? "max virtual-vertex error" : "e_p") + "), " + std::to_string(inputs.size()) + " clips";
  o.x_label = "target (cm)";
  o.y_label = "ratio (raw float bytes / asset bytes)";
  outputs.Add((std::filesystem::path(*out_dir) / "rd_ratio.svg").string(), LinePlotSvg(by_target, o));
  o.title = "Compression ratio vs mean positional distortion";
  o.x_label = "mean e_p (cm)";
  outputs.Add((std::filesystem::path(*out_dir) / "rd_ep.svg").string(), LinePlotSvg(by_ep, o));
  outputs.Commit();
  return 0;
}

int WaveletBasis(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"output", "n", "levels"}, {});
  if (args.help()) {
    std::printf("usage: wavanim wavelet-basis -o FIGURE.svg [--n 64] [--levels 3]\n\n"
                "Plots synthesis basis functions (the inverse transform of unit coefficients): the approximation and\n"
                "one interior and one boundary detail of each level (docs/wavelets.md).\n");
    return 0;
  }
  const auto output = args.value("output");
  if (!output) throw UsageError("-o FIGURE.svg is required");
  const int n = static_cast<int>(args.number("n", 64)), levels = static_cast<int>(args.number("levels", 3));
  if (n < 8 || n > 4096 || levels < 1 || levels > wavelet::LevelCount(n)) throw UsageError("need 8 <= n <= 4096 and 1 <= levels <= log2(n)");
  std::vector<PlotSeries> series;
  std::vector<double> scratch(n);
  auto basis = [&](int index, const std::string& name) {
    std::vector<double> c(n, 0.0);
    c[index] = 1.0;
    wavelet::Inverse<double>(c, scratch, levels);
    PlotSeries s{name, {}, false};
    for (int t = 0; t < n; ++t) s.points.emplace_back(t, c[t]);
    series.push_back(std::move(s));
  };
  const int m = wavelet::ApproximationLength(n, levels);
  basis(m / 2, "approximation s_" + std::to_string(levels));
  for (int l = levels; l >= 1; --l) {
    const int begin = wavelet::ApproximationLength(n, l), end = wavelet::ApproximationLength(n, l - 1);
    basis(begin + (end - begin) / 2, "detail d_" + std::to_string(l));
    basis(begin, "d_" + std::to_string(l) + " at the boundary");
  }
  PlotOptions o;
  o.title = "Cubic interpolating lifting wavelets: synthesis functions, n = " + std::to_string(n) + ", " + std::to_string(levels) + " levels";
  o.x_label = "sample";
  o.y_label = "value";
  o.width = 900;
  WriteFileAtomically(*output, LinePlotSvg(series, o));
  return 0;
}

}  // namespace wavanim::cli
