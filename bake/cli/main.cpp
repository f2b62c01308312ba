// The `wavanim` command-line tool: a thin layer over the bake library.
// Exit codes: 0 success, 1 bad input (one line on stderr), 2 bad usage.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "wavanim/base/error.h"

namespace {

const char* kUsage =
    "usage: wavanim COMMAND [ARGS...]\n"
    "\n"
    "commands:\n"
    "  demo      generate a sample walk, export it to BVH and glTF, re-import and measure (the default job)\n"
    "  inspect   print a summary of a clip file as JSON\n"
    "  convert   convert between BVH, ASF/AMC, glTF and ACL clip files (FBX and Collada in)\n"
    "  retarget  play a clip on another skeleton (joints paired by humanoid role)\n"
    "  compare   measure the error between two clips of one skeleton (e_p, max joint, max virtual vertex)\n"
    "  train-prior  learn a pose prior (Mixture of Factor Analyzers) from clips into a .wprior asset\n"
    "  eval-prior   log-likelihood of other clips' poses under a .wprior (and its Gaussian baseline)\n"
    "  eval-poser   cross-validate the MAP poser against IK, PCA, PPCA and LPCA on held-out poses\n"
    "  pose         one MAP solve from a JSON constraint file\n"
    "  bake         compress a clip (or a folder of clips) into wavelet clip assets (.wclip)\n"
    "  export       decode a .wclip to BVH or glTF\n"
    "  eval         the metrics of a .wclip against its original, as JSON\n"
    "  sample       joint positions of a .wclip as the runtime samples them, as JSON\n"
    "  view         open clips, assets and reports in the browser viewer (serves 127.0.0.1 only)\n"
    "  rd           rate-distortion sweep (PCA, standard, optimized, foot IK) as CSV and SVG\n"
    "  wavelet-basis  plot the wavelet synthesis functions (docs/wavelets.md)\n"
    "  simulate-sensors  read virtual body-worn accelerometers (gyroscopes, trackers) from a clip into CSV\n"
    "  train-synth  learn a sensor-to-pose model (.wsynth) from clips with simulated sensors\n"
    "  synthesize   full-body motion from a sensor CSV through a .wsynth model\n"
    "  eval-synth   every synthesis method on held-out subjects (docs/synthesis.md)\n"
    "  check-sensor-model  the accelerometer model against IMUs recorded with optical mocap\n"
    "  synth-cloud  synthetic depth-camera point clouds of a clip, with its ground truth\n"
    "  track-cloud  track a skeleton through a folder of point-cloud frames (ARTICP) into a BVH\n"
    "  compress-cloud    code a tracked point-cloud sequence as motion plus residual images (.wpcs)\n"
    "  decompress-cloud  decode a .wpcs stream into PLY frames\n"
    "  eval-cloud   tracking and compression on synthetic captures of held-out clips (docs/capture.md)\n"
    "\n"
    "Run 'wavanim COMMAND --help' for a command's options.\n";

}  // namespace

int main(int argc, char** argv) {
  using wavanim::cli::Command;
  const std::map<std::string, Command> commands = {
      {"demo", wavanim::cli::Demo},
      {"inspect", wavanim::cli::Inspect},
      {"convert", wavanim::cli::Convert},
      {"retarget", wavanim::cli::Retarget},
      {"compare", wavanim::cli::Compare},
      {"train-prior", wavanim::cli::TrainPrior},
      {"eval-prior", wavanim::cli::EvalPrior},
      {"eval-poser", wavanim::cli::EvalPoser},
      {"pose", wavanim::cli::Pose},
      {"bake", wavanim::cli::Bake},
      {"export", wavanim::cli::Export},
      {"eval", wavanim::cli::Eval},
      {"sample", wavanim::cli::Sample},
      {"view", wavanim::cli::View},
      {"rd", wavanim::cli::Rd},
      {"wavelet-basis", wavanim::cli::WaveletBasis},
      {"simulate-sensors", wavanim::cli::SimulateSensorsCommand},
      {"train-synth", wavanim::cli::TrainSynth},
      {"synthesize", wavanim::cli::Synthesize},
      {"eval-synth", wavanim::cli::EvalSynth},
      {"check-sensor-model", wavanim::cli::CheckSensorModel},
      {"synth-cloud", wavanim::cli::SynthCloud},
      {"track-cloud", wavanim::cli::TrackCloud},
      {"eval-cloud", wavanim::cli::EvalCloud},
      {"compress-cloud", wavanim::cli::CompressCloud},
      {"decompress-cloud", wavanim::cli::DecompressCloud},
  };
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const auto it = commands.find(name);
  if (it == commands.end()) {
    std::fprintf(stderr, "wavanim: unknown command '%s'\n%s", name.c_str(), kUsage);
    return 2;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  try {
    return it->second(args);
  } catch (const wavanim::UsageError& e) {
    std::fprintf(stderr, "wavanim %s: %s (see 'wavanim %s --help')\n", name.c_str(), e.what(), name.c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "wavanim %s: out of memory: the input needs more memory than this process may use "
                 "(lower --max-frames, --max-joints or --max-input-mb to refuse such files early; docs/security.md)\n",
                 name.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavanim %s: %s\n", name.c_str(), wavanim::ElideForMessage(e.what(), 600).c_str());
    return 1;
  }
}
