#include "wavanim/bake/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wavanim {

namespace {

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto tx = [&](double x) { return o.log_x ? std::log10(std::max(x, 1e-300)) : x; };
  auto ty = [&](double y) { return o.log_y ? std::log10(std::max(y, 1e-300)) : y; };
  for (const auto& s : series)
    for (const auto& [x, y] : s.points) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, tx(x)), x1 = std::max(x1, tx(x)), y0 = std::min(y0, ty(y)), y1 = std::max(y1, ty(y));
    }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pad_y = 0.05 * (y1 - y0);
  y0 -= pad_y, y1 += pad_y;
  const double left = 70, right = 170, top = 40, bottom = 50;
  const double w = o.width - left - right, h = o.height - top - bottom;
  auto px = [&](double x) { return left + (tx(x) - x0) / (x1 - x0) * w; };
  auto py = [&](double y) { return top + h - (ty(y) - y0) / (y1 - y0) * h; };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(o.width) + "\" height=\"" +
                    std::to_string(o.height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Number(left) + "\" y=\"22\" font-size=\"14\">" + Escape(o.title) + "</text>\n";
  svg += "<rect x=\"" + Number(left) + "\" y=\"" + Number(top) + "\" width=\"" + Number(w) + "\" height=\"" + Number(h) +
         "\" fill=\"none\" stroke=\"#444\"/>\n";
  // Five ticks per axis (decades on log axes are labelled with their value).
  for (int k = 0; k <= 4; ++k) {
    const double vx = x0 + (x1 - x0) * k / 4, vy = y0 + (y1 - y0) * k / 4;
    const double sx = left + w * k / 4, sy = top + h - h * k / 4;
    svg += "<text x=\"" + Number(sx) + "\" y=\"" + Number(top + h + 16) + "\" text-anchor=\"middle\">" + Number(o.log_x ? std::pow(10, vx) : vx) + "</text>\n";
    svg += "<text x=\"" + Number(left - 6) + "\" y=\"" + Number(sy + 4) + "\" text-anchor=\"end\">" + Number(o.log_y ? std::pow(10, vy) : vy) + "</text>\n";
    svg += "<line x1=\"" + Number(left) + "\" x2=\"" + Number(left + w) + "\" y1=\"" + Number(sy) + "\" y2=\"" + Number(sy) + "\" stroke=\"#eee\"/>\n";
  }
  svg += "<text x=\"" + Number(left + w / 2) + "\" y=\"" + Number(o.height - 12) + "\" text-anchor=\"middle\">" + Escape(o.x_label) + "</text>\n";
  svg += "<text transform=\"translate(16 " + Number(top + h / 2) + ") rotate(-90)\" text-anchor=\"middle\">" + Escape(o.y_label) + "</text>\n";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const char* colour = kColours[i % 8];
    std::string path;
    for (const auto& [x, y] : series[i].points) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      path += (path.empty() ? "M" : " L") + Number(px(x)) + " " + Number(py(y));
    }
    svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"/>\n";
    if (series[i].markers)
      for (const auto& [x, y] : series[i].points)
        if (std::isfinite(x) && std::isfinite(y))
          svg += "<circle cx=\"" + Number(px(x)) + "\" cy=\"" + Number(py(y)) + "\" r=\"2.5\" fill=\"" + colour + "\"/>\n";
    const double ly = top + 14 + 18.0 * static_cast<double>(i);
    svg += "<line x1=\"" + Number(left + w + 12) + "\" x2=\"" + Number(left + w + 32) + "\" y1=\"" + Number(ly - 4) + "\" y2=\"" + Number(ly - 4) +
           "\" stroke=\"" + colour + "\" stroke-width=\"2\"/>\n";
    svg += "<text x=\"" + Number(left + w + 38) + "\" y=\"" + Number(ly) + "\">" + Escape(series[i].name) + "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace wavanim
