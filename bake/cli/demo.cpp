// The default job: needs no data files. Generates a synthetic walk, prints its
// summary, exports it to BVH and glTF, re-imports both and measures the
// round-trip error with the product's metrics. Later issues extend it to bake
// the clip into a wavelet asset and play it back on many characters.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "arguments.h"
#include "commands.h"
#include "wavanim/bake/clip_summary.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"

namespace wavanim::cli {

namespace {
double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}
}  // namespace

int Demo(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"output-dir", "frames"}, {});
  if (args.help()) {
    std::printf("usage: wavanim demo [--output-dir DIR] [--frames N]\n\n"
                "Generates a procedural walk (31-joint CMU-like skeleton, 120 Hz, default 1200 frames), prints\n"
                "its summary, writes DIR/walk.bvh and DIR/walk.glb (default DIR: wavanim-demo), re-imports both\n"
                "and prints the round-trip errors (cm) and timings.\n");
    return 0;
  }
  const std::string dir = args.value("output-dir").value_or("wavanim-demo");
  const double frames = args.number("frames", 1200);
  if (frames < 1 || frames > 1e7) throw UsageError("--frames must be between 1 and 10^7");
  std::filesystem::create_directories(dir);

  SyntheticWalkOptions walk;
  walk.frames = static_cast<int>(frames);
  auto t0 = std::chrono::steady_clock::now();
  const ImportedClip clip = MakeSyntheticWalk(walk);
  std::printf("generated %d frames in %.2f ms\n%s\n", clip.clip.frame_count, Milliseconds(t0),
              ClipSummaryJson(clip).c_str());

  std::printf("\n%-10s %10s %10s %10s %14s %12s %12s\n", "format", "bytes", "export ms", "import ms", "e_p (cm)",
              "max joint", "max vv (cm)");
  for (const char* name : {"walk.bvh", "walk.glb"}) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    t0 = std::chrono::steady_clock::now();
    ExportClip(clip, path);
    const double export_ms = Milliseconds(t0);
    t0 = std::chrono::steady_clock::now();
    const ImportedClip back = ImportClip(path);
    const double import_ms = Milliseconds(t0);
    const ErrorReport r = MeasureError(clip.clip, back.clip);
    std::printf("%-10s %10ju %10.2f %10.2f %14.3g %12.3g %12.3g\n", name, static_cast<std::uintmax_t>(std::filesystem::file_size(path)),
                export_ms, import_ms, r.positional_distortion_cm, r.max_joint_error_cm, r.max_virtual_vertex_error_cm);
  }
  std::printf("\nwrote %s/walk.bvh and %s/walk.glb\n", dir.c_str(), dir.c_str());
  return 0;
}

}  // namespace wavanim::cli
