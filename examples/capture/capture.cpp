// wavanim-capture: the capture module end to end on a synthetic subject.
// A procedural walk dressed in capsules is seen by depth cameras (a stream
// of point clouds), tracked frame by frame with ARTICP, the stream coded as
// motion plus residual images (.wpcs) and decoded again; the joint error,
// the tracking speed, the sizes and the geometry PSNR are printed.
//   wavanim-capture [--frames 60] [--points 10000] [--noise 0.5] [--residuals 100] [--quiet]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/capture/articulated_icp.h"
#include "wavanim/capture/capture_metrics.h"
#include "wavanim/capture/cloud_stream.h"
#include "wavanim/capture/cloud_synthesis.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/runtime/local_pose.h"

using namespace wavanim;
using namespace wavanim::capture;

int main(int argc, char** argv) {
  int frames = 60, residuals = 100;
  CloudSynthesisOptions synth;
  synth.noise_cm = 0.5;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> double {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atof(argv[++i]);
    };
    if (a == "--frames") frames = static_cast<int>(value());
    else if (a == "--points") synth.points = static_cast<int>(value());
    else if (a == "--noise") synth.noise_cm = value();
    else if (a == "--residuals") residuals = static_cast<int>(value());
    else if (a == "--quiet") quiet = true;
    else {
      std::fprintf(stderr, "usage: wavanim-capture [--frames 60] [--points 10000] [--noise 0.5] [--residuals 100] [--quiet]\n");
      return 2;
    }
  }
  if (frames < 2 || frames > 10000 || synth.points < 100 || residuals < 0 || residuals > 400) {
    std::fprintf(stderr, "wavanim-capture: --frames in [2, 10000], --points >= 100, --residuals in [0, 400]\n");
    return 2;
  }
  try {
    // The subject: 30 Hz frames of a procedural walk (the ground truth).
    SyntheticWalkOptions walk;
    walk.frames = frames * 4;
    const Clip truth = SubsampleClip(MakeSyntheticWalk(walk).clip, 30.0);
    const Skeleton& skeleton = *truth.skeleton;
    const ArticulatedBody body = ArticulatedBody::FromSkeleton(skeleton);
    const std::vector<DepthCamera> cameras = RingOfCamerasAround(truth, body.height(), synth.cameras, synth.camera_distance);
    std::vector<PointCloud> clouds;
    std::vector<glm::dmat4> model(static_cast<std::size_t>(skeleton.joint_count()));
    for (int f = 0; f < truth.frame_count; ++f) {
      ComputeModelMatrices(truth, f, model);
      clouds.push_back(SynthesizeCloud(body, model, cameras, synth, static_cast<std::uint64_t>(f)));
    }
    // Tracking, one cloud at a time, from the true first pose.
    std::vector<TransformT<double>> pose(static_cast<std::size_t>(skeleton.joint_count()));
    ClipFrameLocalPose<double>(truth, 0, pose);
    ArticulatedTracker tracker(skeleton, body, pose, clouds[0]);
    Clip tracked;
    tracked.skeleton = truth.skeleton;
    tracked.sample_rate = truth.sample_rate;
    tracked.Allocate(truth.frame_count);
    PoseClipWriter writer(&tracked);
    writer.Store(0, pose);
    double ms = 0.0;
    for (int f = 1; f < truth.frame_count; ++f) {
      tracker.Track(clouds[static_cast<std::size_t>(f)]);
      tracker.LocalPose(pose);
      writer.Store(f, pose);
      ms += tracker.stats().milliseconds;
      if (!quiet) std::printf("frame %d: %.2f ms, %d links re-fitted\n", f, tracker.stats().milliseconds, tracker.stats().refitted_links);
    }
    // The stream, coded and decoded.
    std::vector<PointCloud> link_models;
    for (std::size_t l = 0; l < body.links().size(); ++l) link_models.push_back(tracker.link_model(static_cast<int>(l)));
    CloudStreamOptions options;
    options.residual_percent = residuals;
    CloudStreamReport report;
    const std::string bytes = EncodeCloudStream(body, link_models, tracked, clouds, options, &report);
    const CloudStreamReader reader(bytes, "capture.wpcs");
    double d1 = 0.0, d2 = 0.0;
    for (int f = 0; f < reader.frame_count(); ++f) {
      const GeometryPsnr psnr = MeasureGeometryPsnr(clouds[static_cast<std::size_t>(f)], reader.DecodeFrame(f));
      d1 += psnr.d1_db, d2 += psnr.d2_db;
    }
    std::printf("%d frames of %zu points on %zu links: joint error %.2f cm, tracking %.2f ms per frame (%.0f fps)\n", truth.frame_count,
                clouds[1].size(), body.links().size(), 100.0 * MeanJointError(truth, tracked), ms / (truth.frame_count - 1),
                1000.0 * (truth.frame_count - 1) / ms);
    std::printf("stream with %d %% residuals: %zu bytes (%.0f per frame), %.1f:1, D1 %.1f dB, D2 %.1f dB\n", residuals, report.bytes,
                static_cast<double>(report.bytes) / truth.frame_count, report.ratio(), d1 / reader.frame_count(), d2 / reader.frame_count());
    std::printf("%d frames done\n", truth.frame_count);
  } catch (const Error& e) {
    std::fprintf(stderr, "wavanim-capture: %s\n", e.what());
    return 1;
  }
  return 0;
}
