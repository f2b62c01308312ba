#pragma once

#include <string>

namespace wavanim::bench {
void SetDataDir(const std::string& dir);
void RegisterRuntimeBenchmarks();
}  // namespace wavanim::bench
