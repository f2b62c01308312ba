// libFuzzer: the sensor CSV, sensor layout and recorded-trial table readers.
// Every input either loads into a consistent stream (times increasing, values
// finite, one row per time) or table, or is refused with an ImportError naming
// the file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wavanim/base/error.h"
#include "wavanim/synthesis/column_table.h"
#include "wavanim/synthesis/sensor_layout.h"
#include "wavanim/synthesis/sensor_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const wavanim::SensorStream s = wavanim::ParseSensorCsv(text, "fuzz.csv");
    if (s.values.size() != s.times.size() * s.channels.size() || s.times.empty()) __builtin_trap();
    for (std::size_t i = 1; i < s.times.size(); ++i)
      if (!(s.times[i] > s.times[i - 1])) __builtin_trap();
    for (const float v : s.values)
      if (!std::isfinite(v)) __builtin_trap();
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.csv") == std::string_view::npos) __builtin_trap();
  }
  try {
    const wavanim::SensorLayout layout = wavanim::ParseSensorLayout(text, "fuzz.json");
    if (!layout.Validate().empty()) __builtin_trap();
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.json") == std::string_view::npos) __builtin_trap();
  }
  try {
    const wavanim::ColumnTable t = wavanim::ParseColumnTable(text, "fuzz_trial.csv");
    if (t.rows.empty()) __builtin_trap();
    for (const auto& row : t.rows) {
      if (row.size() != t.names.size()) __builtin_trap();
      for (const double v : row)
        if (!std::isfinite(v)) __builtin_trap();
    }
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz_trial.csv") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
