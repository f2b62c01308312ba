// Command-line options shared by the capture commands (track-cloud, eval-cloud).
#pragma once

#include <set>
#include <string>

#include "arguments.h"
#include "wavanim/capture/articulated_icp.h"
#include "wavanim/capture/cloud_stream.h"

namespace wavanim::cli {

// --NAME as an integer in [low, high] (fallback when absent); UsageError otherwise.
int IntegerOption(const Arguments& args, const std::string& name, int fallback, int low, int high);

// --iterations, --threshold, --max-distance, --model-points, --body-points, --subtree
extern const std::set<std::string> kTrackerOptionNames;
extern const char* kTrackerOptionsHelp;
capture::TrackerOptions TrackerOptionsFrom(const Arguments& args);

// --depth-step, --jpeg-quality, --motion-error (the stream's coding; the
// residual level is each command's own option)
extern const std::set<std::string> kStreamOptionNames;
extern const char* kStreamOptionsHelp;
capture::CloudStreamOptions StreamOptionsFrom(const Arguments& args);

}  // namespace wavanim::cli
