// The `wavanim` sub-commands. Each takes the arguments after its name and
// returns the exit code; errors are thrown (UsageError -> 2, others -> 1).
#pragma once

#include <string>
#include <vector>

namespace wavanim::cli {

using Command = int (*)(const std::vector<std::string>& args);

int Demo(const std::vector<std::string>& args);
int Inspect(const std::vector<std::string>& args);
int Convert(const std::vector<std::string>& args);
int Retarget(const std::vector<std::string>& args);
int Compare(const std::vector<std::string>& args);
int TrainPrior(const std::vector<std::string>& args);
int EvalPrior(const std::vector<std::string>& args);
int EvalPoser(const std::vector<std::string>& args);
int Pose(const std::vector<std::string>& args);
int Bake(const std::vector<std::string>& args);
int Export(const std::vector<std::string>& args);
int Eval(const std::vector<std::string>& args);
int Sample(const std::vector<std::string>& args);
int View(const std::vector<std::string>& args);
int Rd(const std::vector<std::string>& args);
int WaveletBasis(const std::vector<std::string>& args);
int SimulateSensorsCommand(const std::vector<std::string>& args);
int TrainSynth(const std::vector<std::string>& args);
int Synthesize(const std::vector<std::string>& args);
int EvalSynth(const std::vector<std::string>& args);
int CheckSensorModel(const std::vector<std::string>& args);
int SynthCloud(const std::vector<std::string>& args);
int TrackCloud(const std::vector<std::string>& args);
int EvalCloud(const std::vector<std::string>& args);
int CompressCloud(const std::vector<std::string>& args);
int DecompressCloud(const std::vector<std::string>& args);

}  // namespace wavanim::cli
