#include "wavanim/capture/pcd_io.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "lzf_decompress.h"
#include "line_words.h"
#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim::capture {

namespace {

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';  // I, U or F
  std::size_t count = 1;
  std::size_t offset = 0;  // in a binary (AoS) point
};


template <typename T>
T Number(std::string_view w, const std::string& file, int line, const char* what) {
  T v{};
  const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || p != w.data() + w.size())
    throw ImportError(file, std::to_string(line), std::string(what) + ": '" + std::string(w) + "' is not a valid number");
  return v;
}

double Decode(const char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      { double v; std::memcpy(&v, p, 8); return v; }
    case 'U':
      if (f.size == 1) return static_cast<unsigned char>(*p);
      if (f.size == 2) { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
      { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    default:
      if (f.size == 1) return static_cast<signed char>(*p);
      if (f.size == 2) { std::int16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::int32_t v; std::memcpy(&v, p, 4); return v; }
      { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
  }
}

// The packed colour: rgb is a float whose bits are 0x00RRGGBB, rgba a uint 0xAARRGGBB.
Rgb UnpackColour(const char* p) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, p, 4);
  return {static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8), static_cast<std::uint8_t>(bits)};
}

}  // namespace

PcdCloud ParsePcd(std::string_view bytes, const std::string& file, std::uint64_t max_points) {
  std::vector<Field> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_points = false;
  std::string data;
  glm::vec3 viewpoint(0.0f);
  std::size_t pos = 0;
  int line = 0;
  while (data.empty()) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end > (1u << 16))
      throw ImportError(file, std::to_string(line + 1), "no DATA line within the first 64 KiB (not a PCD file, or truncated)");
    const auto w = LineWords(bytes.substr(pos, end - pos));
    pos = end + 1;
    ++line;
    if (w.empty() || w[0][0] == '#') continue;
    const std::string key(w[0]);
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      fields.clear();
      for (std::size_t i = 1; i < w.size(); ++i) fields.push_back({std::string(w[i])});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (w.size() != fields.size() + 1)
        throw ImportError(file, std::to_string(line), key + " has " + std::to_string(w.size() - 1) + " entries for " + std::to_string(fields.size()) + " fields");
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (key == "SIZE") fields[i].size = Number<std::size_t>(w[i + 1], file, line, "SIZE");
        if (key == "COUNT") fields[i].count = Number<std::size_t>(w[i + 1], file, line, "COUNT");
        if (key == "TYPE") {
          if (w[i + 1].size() != 1 || (w[i + 1][0] != 'F' && w[i + 1][0] != 'U' && w[i + 1][0] != 'I'))
            throw ImportError(file, std::to_string(line), "TYPE '" + std::string(w[i + 1]) + "' is not F, U or I");
          fields[i].type = w[i + 1][0];
        }
      }
    } else if (key == "WIDTH" && w.size() == 2) {
      width = Number<std::uint64_t>(w[1], file, line, "WIDTH");
    } else if (key == "HEIGHT" && w.size() == 2) {
      height = Number<std::uint64_t>(w[1], file, line, "HEIGHT");
    } else if (key == "POINTS" && w.size() == 2) {
      points = Number<std::uint64_t>(w[1], file, line, "POINTS");
      have_points = true;
    } else if (key == "VIEWPOINT" && w.size() == 8) {
      for (int a = 0; a < 3; ++a) viewpoint[a] = Number<float>(w[1 + a], file, line, "VIEWPOINT");
      if (!std::isfinite(viewpoint.x) || !std::isfinite(viewpoint.y) || !std::isfinite(viewpoint.z))
        throw ImportError(file, std::to_string(line), "VIEWPOINT is not finite");
    } else if (key == "DATA" && w.size() == 2) {
      data = std::string(w[1]);
      if (data != "ascii" && data != "binary" && data != "binary_compressed")
        throw ImportError(file, std::to_string(line), "unknown DATA '" + data + "'");
    } else {
      throw ImportError(file, std::to_string(line), "unknown or malformed header line '" + key + "'");
    }
  }
  const std::string where = std::to_string(line);
  if (width != 0 && height > UINT64_MAX / width) throw ImportError(file, "header", "WIDTH x HEIGHT overflows");
  if (!have_points) points = width * height;
  else if (width * height != points)
    throw ImportError(file, "header", "WIDTH x HEIGHT = " + std::to_string(width * height) + " is not POINTS " + std::to_string(points));
  if (points > max_points) throw ImportError(file, "header", std::to_string(points) + " points exceed the cap of " + std::to_string(max_points));
  int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, irgb = -1;
  std::size_t stride = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    if (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8) throw ImportError(file, "header", "field '" + f.name + "' has size " + std::to_string(f.size));
    if (f.type == 'F' && f.size != 4 && f.size != 8) throw ImportError(file, "header", "float field '" + f.name + "' has size " + std::to_string(f.size));
    if (f.count == 0 || f.count > 4096) throw ImportError(file, "header", "field '" + f.name + "' has count " + std::to_string(f.count));
    f.offset = stride;
    stride += f.size * f.count;
    const int k = static_cast<int>(i);
    if (f.count == 1) {
      if (f.name == "x") ix = k;
      if (f.name == "y") iy = k;
      if (f.name == "z") iz = k;
      if (f.name == "normal_x") inx = k;
      if (f.name == "normal_y") iny = k;
      if (f.name == "normal_z") inz = k;
      if ((f.name == "rgb" || f.name == "rgba") && f.size == 4) irgb = k;
    }
  }
  if (ix < 0 || iy < 0 || iz < 0) throw ImportError(file, "header", "no x, y and z fields");
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
  const std::string_view body = bytes.substr(pos);
  // Raw point bytes in AoS order (binary) or SoA (binary_compressed): a
  // function that returns a pointer to field k of point i.
  std::string soa;
  auto check_size = [&](std::uint64_t have, const char* what) {
    if (stride == 0 || points > have / stride)
      throw ImportError(file, where, std::string(what) + ": " + std::to_string(points) + " points of " + std::to_string(stride) +
                                         " bytes need more than the " + std::to_string(have) + " bytes present");
  };
  PcdCloud out;
  out.width = width, out.height = height, out.viewpoint = viewpoint;
  PointCloud& cloud = out.cloud;
  cloud.positions.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(points, body.size() / 8)));  // a hint, never more than the file could hold
  auto add = [&](auto&& value, auto&& colour, std::uint64_t i, const std::string& at) {
    const glm::vec3 p(static_cast<float>(value(ix)), static_cast<float>(value(iy)), static_cast<float>(value(iz)));
    if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z)) { ++out.missing; return; }
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw ImportError(file, at, "point " + std::to_string(i) + " has an infinite coordinate");
    cloud.positions.push_back(p);
    if (normals) {
      const glm::vec3 n(static_cast<float>(value(inx)), static_cast<float>(value(iny)), static_cast<float>(value(inz)));
      if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
        throw ImportError(file, at, "point " + std::to_string(i) + " has a non-finite normal");
      cloud.normals.push_back(n);
    }
    if (irgb >= 0) cloud.colors.push_back(colour());
  };
  if (data == "ascii") {
    if (points > body.size() / (2 * fields.size()) + 1)
      throw ImportError(file, where, std::to_string(points) + " points of " + std::to_string(fields.size()) + " values cannot fit in the " + std::to_string(body.size()) + " bytes of data");
    // Where each field's values start on a line, and how many a line has.
    std::size_t needed = 0;
    std::vector<std::size_t> first(fields.size());
    for (std::size_t k = 0; k < fields.size(); ++k) first[k] = needed, needed += fields[k].count;
    std::size_t p = 0;
    int l = line;
    for (std::uint64_t i = 0; i < points; ++i) {
      std::vector<std::string_view> w;
      while (w.empty()) {
        if (p >= body.size()) throw ImportError(file, std::to_string(l), "file ends after " + std::to_string(i) + " of " + std::to_string(points) + " points");
        const std::size_t e = body.find('\n', p);
        w = LineWords(body.substr(p, e == std::string_view::npos ? std::string_view::npos : e - p));
        p = e == std::string_view::npos ? body.size() : e + 1;
        ++l;
      }
      if (w.size() != needed) throw ImportError(file, std::to_string(l), "expected " + std::to_string(needed) + " values, found " + std::to_string(w.size()));
      auto value = [&](int k) {
        const std::string_view s = w[first[static_cast<std::size_t>(k)]];
        if (s == "nan" || s == "NaN" || s == "-nan") return std::nan("");
        return Number<double>(s, file, l, fields[static_cast<std::size_t>(k)].name.c_str());
      };
      auto colour = [&]() -> Rgb {
        const Field& f = fields[static_cast<std::size_t>(irgb)];
        const std::string_view s = w[first[static_cast<std::size_t>(irgb)]];
        std::uint32_t bits = 0;
        if (f.type == 'F') {
          const float v = Number<float>(s, file, l, "rgb");
          std::memcpy(&bits, &v, 4);
        } else {
          bits = Number<std::uint32_t>(s, file, l, "rgba");
        }
        return {static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8), static_cast<std::uint8_t>(bits)};
      };
      add(value, colour, i, std::to_string(l));
    }
    return out;
  }
  if (data == "binary") {
    check_size(body.size(), "binary data");
    for (std::uint64_t i = 0; i < points; ++i) {
      const char* base = body.data() + i * stride;
      auto value = [&](int k) { return Decode(base + fields[static_cast<std::size_t>(k)].offset, fields[static_cast<std::size_t>(k)]); };
      auto colour = [&] { return UnpackColour(base + fields[static_cast<std::size_t>(irgb)].offset); };
      add(value, colour, i, "byte " + std::to_string(pos + i * stride));
    }
    return out;
  }
  // binary_compressed: u32 compressed size, u32 uncompressed size, LZF bytes
  // holding every field's values for all points in turn (SoA).
  if (body.size() < 8) throw ImportError(file, "byte " + std::to_string(pos), "binary_compressed data shorter than its 8-byte size header");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, body.data(), 4);
  std::memcpy(&uncompressed, body.data() + 4, 4);
  if (compressed > body.size() - 8)
    throw ImportError(file, "byte " + std::to_string(pos), "compressed size " + std::to_string(compressed) + " exceeds the " + std::to_string(body.size() - 8) + " bytes present");
  check_size(uncompressed, "binary_compressed data");
  if (static_cast<std::uint64_t>(uncompressed) != points * stride)
    throw ImportError(file, "byte " + std::to_string(pos + 4), "uncompressed size " + std::to_string(uncompressed) + " is not POINTS x point size " + std::to_string(points * stride));
  // A 3-byte LZF back-reference yields at most 264 bytes: bound the allocation by the input.
  if (uncompressed / 88 > compressed + 1) throw ImportError(file, "byte " + std::to_string(pos + 4), "uncompressed size is larger than LZF can expand " + std::to_string(compressed) + " bytes to");
  if (std::string e = LzfDecompress(body.substr(8, compressed), uncompressed, &soa); !e.empty()) throw ImportError(file, "byte " + std::to_string(pos + 8), e);
  std::vector<std::size_t> field_start(fields.size());
  for (std::size_t k = 0, at = 0; k < fields.size(); ++k) field_start[k] = at, at += static_cast<std::size_t>(points) * fields[k].size * fields[k].count;
  for (std::uint64_t i = 0; i < points; ++i) {
    auto at = [&](int k) { const Field& f = fields[static_cast<std::size_t>(k)]; return soa.data() + field_start[static_cast<std::size_t>(k)] + i * f.size * f.count; };
    auto value = [&](int k) { return Decode(at(k), fields[static_cast<std::size_t>(k)]); };
    auto colour = [&] { return UnpackColour(at(irgb)); };
    add(value, colour, i, "point " + std::to_string(i));
  }
  return out;
}

PcdCloud ReadPcdFile(const std::string& path, std::uint64_t max_points) { return ParsePcd(ReadFileBytes(path), path, max_points); }

}  // namespace wavanim::capture
