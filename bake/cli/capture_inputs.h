// Command-line options shared by the capture commands (track-cloud, eval-cloud).
#pragma once

#include <set>
#include <string>

#include "arguments.h"
#include "wavanim/capture/articulated_icp.h"

namespace wavanim::cli {

// --iterations, --threshold, --max-distance, --model-points, --body-points, --subtree
extern const std::set<std::string> kTrackerOptionNames;
extern const char* kTrackerOptionsHelp;
capture::TrackerOptions TrackerOptionsFrom(const Arguments& args);

}  // namespace wavanim::cli
