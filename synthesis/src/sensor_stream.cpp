#include "wavanim/synthesis/sensor_stream.h"

#include <charconv>
#include <cmath>
#include <set>

#include "wavanim/base/error.h"
#include "wavanim/base/number_format.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) return fields;
    begin = comma + 1;
  }
}

}  // namespace

double SensorStream::rate() const {
  if (times.size() < 2) return 0.0;
  return static_cast<double>(times.size() - 1) / (times.back() - times.front());
}

int SensorStream::FindChannel(std::string_view name) const {
  for (int c = 0; c < channel_count(); ++c)
    if (channels[c] == name) return c;
  return -1;
}

std::vector<int> SensorStream::Columns(const std::vector<std::string>& names, const std::string& what) const {
  std::vector<int> columns;
  for (const std::string& name : names) {
    const int c = FindChannel(name);
    if (c < 0) throw Error(ElideForMessage(what, 200) + ": no column " + name + " (the model reads it)");
    columns.push_back(c);
  }
  return columns;
}

SensorStream ParseSensorCsv(std::string_view text, const std::string& file) {
  SensorStream s;
  bool have_header = false;
  std::size_t line_number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string_view line = Trim(text.substr(begin, end - begin));
    begin = end + 1;
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const std::string where = std::to_string(line_number);
    const std::vector<std::string_view> fields = SplitFields(line);
    if (!have_header) {
      if (fields.front() != "time") throw ImportError(file, where, "the header's first column must be 'time'");
      if (fields.size() < 2) throw ImportError(file, where, "the header names no sensor channel");
      std::set<std::string_view> seen;
      for (std::size_t i = 1; i < fields.size(); ++i) {
        if (fields[i].empty()) throw ImportError(file, where, "column " + std::to_string(i + 1) + " has no name");
        if (!seen.insert(fields[i]).second) throw ImportError(file, where, "column '" + ElideForMessage(fields[i], 80) + "' appears twice");
        s.channels.emplace_back(fields[i]);
      }
      have_header = true;
      continue;
    }
    if (fields.size() != s.channels.size() + 1)
      throw ImportError(file, where, "expected " + std::to_string(s.channels.size() + 1) + " values, found " + std::to_string(fields.size()));
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = 0.0;
      const char* first = fields[i].data();
      const char* last = first + fields[i].size();
      const auto [ptr, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || ptr != last || !std::isfinite(v))
        throw ImportError(file, where, "column " + std::to_string(i + 1) + " ('" + ElideForMessage(fields[i], 40) + "') is not a finite number");
      if (i == 0) {
        if (!s.times.empty() && !(v > s.times.back()))
          throw ImportError(file, where, "time " + std::string(fields[i]) + " does not increase (previous row " + std::to_string(s.times.back()) + ")");
        s.times.push_back(v);
      } else {
        if (std::abs(v) > 3.0e38) throw ImportError(file, where, "column " + std::to_string(i + 1) + " is out of float range");
        s.values.push_back(static_cast<float>(v));
      }
    }
  }
  if (!have_header) throw ImportError(file, "", "no header line (expected 'time,<sensor>.<axis>,...')");
  if (s.times.empty()) throw ImportError(file, "", "no sensor frames");
  return s;
}

SensorStream ReadSensorCsv(const std::string& path) { return ParseSensorCsv(ReadFileBytes(path), path); }

std::string SensorCsvText(const SensorStream& s) {
  std::string out = "time";
  for (const std::string& c : s.channels) out += "," + c;
  out += "\n";
  for (int f = 0; f < s.frame_count(); ++f) {
    AppendNumber(out, s.times[f], 15);
    for (int c = 0; c < s.channel_count(); ++c) {
      out += ",";
      AppendExactNumber(out, s.frame(f)[c], 1.0);
    }
    out += "\n";
  }
  return out;
}

}  // namespace wavanim
