// Minimal SVG line plots for the tools' figures (rate-distortion curves,
// wavelet basis functions). Deterministic text output.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace wavanim {

struct PlotSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in order
  bool markers = true;
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  int width = 720, height = 440;
};

std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace wavanim
