#include "wavanim/capture/ply_io.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "line_words.h"
#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim::capture {

namespace {

enum class Encoding { kAscii, kLittle, kBig };

enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<Scalar> ParseScalar(std::string_view s) {
  if (s == "char" || s == "int8") return Scalar::kInt8;
  if (s == "uchar" || s == "uint8") return Scalar::kUint8;
  if (s == "short" || s == "int16") return Scalar::kInt16;
  if (s == "ushort" || s == "uint16") return Scalar::kUint16;
  if (s == "int" || s == "int32") return Scalar::kInt32;
  if (s == "uint" || s == "uint32") return Scalar::kUint32;
  if (s == "float" || s == "float32") return Scalar::kFloat32;
  if (s == "double" || s == "float64") return Scalar::kFloat64;
  return std::nullopt;
}

std::size_t ScalarBytes(Scalar t) {
  switch (t) {
    case Scalar::kInt8: case Scalar::kUint8: return 1;
    case Scalar::kInt16: case Scalar::kUint16: return 2;
    case Scalar::kInt32: case Scalar::kUint32: case Scalar::kFloat32: return 4;
    case Scalar::kFloat64: return 8;
  }
  return 1;
}

// Colour channels as 0..255 whatever their type.
double ColourScale(Scalar t) {
  switch (t) {
    case Scalar::kFloat32: case Scalar::kFloat64: return 255.0;
    case Scalar::kUint16: case Scalar::kInt16: return 1.0 / 257.0;
    default: return 1.0;
  }
}

struct Property {
  std::string name;
  Scalar type = Scalar::kFloat32;
  bool list = false;
  Scalar count_type = Scalar::kUint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

// What the vertex element's properties mean to us.
enum Role { kX, kY, kZ, kNx, kNy, kNz, kRed, kGreen, kBlue, kRoleCount, kOther = kRoleCount };

int RoleOf(std::string_view name) {
  static constexpr std::pair<std::string_view, int> kNames[] = {
      {"x", kX}, {"y", kY}, {"z", kZ}, {"nx", kNx}, {"ny", kNy}, {"nz", kNz},
      {"normal_x", kNx}, {"normal_y", kNy}, {"normal_z", kNz},
      {"red", kRed}, {"green", kGreen}, {"blue", kBlue},
      {"diffuse_red", kRed}, {"diffuse_green", kGreen}, {"diffuse_blue", kBlue}, {"r", kRed}, {"g", kGreen}, {"b", kBlue}};
  for (const auto& [n, r] : kNames)
    if (n == name) return r;
  return kOther;
}


class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, std::size_t pos, bool big, const std::string& file)
      : bytes_(bytes), pos_(pos), big_(big), file_(file) {}
  double Read(Scalar t, const char* what) {
    const std::size_t n = ScalarBytes(t);
    if (bytes_.size() - pos_ < n) throw ImportError(file_, "byte " + std::to_string(pos_), std::string("file ends inside ") + what);
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    if (big_ != (std::endian::native == std::endian::big))
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    pos_ += n;
    switch (t) {
      case Scalar::kInt8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case Scalar::kUint8: return b[0];
      case Scalar::kInt16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Scalar::kUint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Scalar::kInt32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Scalar::kUint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Scalar::kFloat32: { float v; std::memcpy(&v, b, 4); return v; }
      case Scalar::kFloat64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0.0;
  }
  void Skip(std::uint64_t n, const char* what) {
    if (bytes_.size() - pos_ < n) throw ImportError(file_, "byte " + std::to_string(pos_), std::string("file ends inside ") + what);
    pos_ += static_cast<std::size_t>(n);
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  bool big_;
  const std::string& file_;
};

// ASCII body: one element instance per line, numbers separated by blanks.
class AsciiCursor {
 public:
  AsciiCursor(std::string_view bytes, std::size_t pos, int line, const std::string& file)
      : bytes_(bytes), pos_(pos), line_(line), file_(file) {}
  void NextLine() {
    // Skip blank lines; each instance starts a new line.
    for (;;) {
      if (pos_ >= bytes_.size()) throw ImportError(file_, std::to_string(line_), "file ends before every element was read");
      const std::size_t end = bytes_.find('\n', pos_);
      line_text_ = bytes_.substr(pos_, end == std::string_view::npos ? std::string_view::npos : end - pos_);
      pos_ = end == std::string_view::npos ? bytes_.size() : end + 1;
      ++line_;
      words_ = LineWords(line_text_);
      next_ = 0;
      if (!words_.empty()) return;
    }
  }
  double Read(const char* what) {
    if (next_ >= words_.size()) throw ImportError(file_, std::to_string(line_), std::string("line ends before ") + what);
    const std::string_view w = words_[next_++];
    double v = 0.0;
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || p != w.data() + w.size())
      throw ImportError(file_, std::to_string(line_), std::string(what) + ": '" + std::string(w) + "' is not a number");
    return v;
  }
  int line() const { return line_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  int line_;
  const std::string& file_;
  std::string_view line_text_;
  std::vector<std::string_view> words_;
  std::size_t next_ = 0;
};

}  // namespace

PointCloud ParsePly(std::string_view bytes, const std::string& file, const PlyReadOptions& options) {
  // ---- header ----
  constexpr std::size_t kMaxHeader = 1 << 16;
  std::size_t pos = 0;
  int line_number = 0;
  auto next_line = [&]() -> std::string_view {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end > kMaxHeader)
      throw ImportError(file, std::to_string(line_number + 1), "no end_header within the first 64 KiB (not a PLY file, or truncated)");
    std::string_view l = bytes.substr(pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    pos = end + 1;
    ++line_number;
    return l;
  };
  if (bytes.substr(0, 3) != "ply") throw ImportError(file, "1", "not a PLY file (it does not start with 'ply')");
  next_line();
  std::optional<Encoding> encoding;
  std::vector<Element> elements;
  for (;;) {
    const std::string_view l = next_line();
    const auto w = LineWords(l);
    const std::string where = std::to_string(line_number);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() < 2) throw ImportError(file, where, "format line without an encoding");
      if (w[1] == "ascii") encoding = Encoding::kAscii;
      else if (w[1] == "binary_little_endian") encoding = Encoding::kLittle;
      else if (w[1] == "binary_big_endian") encoding = Encoding::kBig;
      else throw ImportError(file, where, "unknown PLY format '" + std::string(w[1]) + "'");
    } else if (w[0] == "element") {
      if (w.size() != 3) throw ImportError(file, where, "expected 'element NAME COUNT'");
      Element e;
      e.name = std::string(w[1]);
      const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size())
        throw ImportError(file, where, "element count '" + std::string(w[2]) + "' is not a non-negative integer");
      elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (elements.empty()) throw ImportError(file, where, "property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        const auto count_type = ParseScalar(w[2]), type = ParseScalar(w[3]);
        if (!count_type || !type) throw ImportError(file, where, "unknown list property types");
        if (*count_type == Scalar::kFloat32 || *count_type == Scalar::kFloat64) throw ImportError(file, where, "a list count must be an integer type");
        p.list = true, p.count_type = *count_type, p.type = *type, p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        const auto type = ParseScalar(w[1]);
        if (!type) throw ImportError(file, where, "unknown property type '" + std::string(w[1]) + "'");
        p.type = *type, p.name = std::string(w[2]);
      } else {
        throw ImportError(file, where, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      throw ImportError(file, where, "unknown header keyword '" + std::string(w[0]) + "'");
    }
  }
  if (!encoding) throw ImportError(file, "header", "no format line");
  const Element* vertex = nullptr;
  for (const Element& e : elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) throw ImportError(file, "header", "no vertex element");
  int role_index[kRoleCount];
  std::fill(std::begin(role_index), std::end(role_index), -1);
  for (std::size_t i = 0; i < vertex->properties.size(); ++i) {
    const int r = RoleOf(vertex->properties[i].name);
    if (r != kOther && !vertex->properties[i].list && role_index[r] < 0) role_index[r] = static_cast<int>(i);
  }
  if (role_index[kX] < 0 || role_index[kY] < 0 || role_index[kZ] < 0) throw ImportError(file, "header", "the vertex element has no x, y and z");
  const bool normals = role_index[kNx] >= 0 && role_index[kNy] >= 0 && role_index[kNz] >= 0;
  const bool colours = role_index[kRed] >= 0 && role_index[kGreen] >= 0 && role_index[kBlue] >= 0;
  if (vertex->count > options.max_points)
    throw ImportError(file, "header", std::to_string(vertex->count) + " vertices exceed the cap of " + std::to_string(options.max_points));
  // Every instance takes at least one byte (binary) or two characters (ASCII):
  // a count the file cannot hold is refused before allocation.
  const std::uint64_t body = bytes.size() - pos;
  auto min_bytes = [&](const Element& e) {
    std::uint64_t per = 0;
    for (const Property& p : e.properties) per += p.list ? ScalarBytes(p.count_type) : ScalarBytes(p.type);
    return *encoding == Encoding::kAscii ? 2 * std::max<std::uint64_t>(e.properties.size(), 1) : std::max<std::uint64_t>(per, 1);
  };
  {
    std::uint64_t need = 0;
    for (const Element& e : elements) {
      const std::uint64_t m = min_bytes(e), left = body > need ? body - need : 0;
      if (e.count > (left + 1) / m)  // + 1: the last ASCII line may lack its line break
        throw ImportError(file, "header", "element '" + e.name + "' claims " + std::to_string(e.count) + " instances, more than the " +
                                              std::to_string(body) + " bytes after the header can hold");
      need += e.count * m;
    }
  }
  PointCloud cloud;
  cloud.positions.resize(static_cast<std::size_t>(vertex->count));
  if (normals) cloud.normals.resize(cloud.positions.size());
  if (colours) cloud.colors.resize(cloud.positions.size());
  std::vector<double> values(vertex->properties.size());
  auto store = [&](std::size_t i, std::size_t at_byte, int at_line) {
    auto where = [&] { return *encoding == Encoding::kAscii ? std::to_string(at_line) : "byte " + std::to_string(at_byte); };
    auto v = [&](int role) { return values[static_cast<std::size_t>(role_index[role])]; };
    const glm::vec3 p(static_cast<float>(v(kX)), static_cast<float>(v(kY)), static_cast<float>(v(kZ)));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw ImportError(file, where(), "vertex " + std::to_string(i) + " has a non-finite position");
    cloud.positions[i] = p;
    if (normals) {
      const glm::vec3 n(static_cast<float>(v(kNx)), static_cast<float>(v(kNy)), static_cast<float>(v(kNz)));
      if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
        throw ImportError(file, where(), "vertex " + std::to_string(i) + " has a non-finite normal");
      cloud.normals[i] = n;
    }
    if (colours) {
      for (int c = 0; c < 3; ++c) {
        const double x = v(kRed + c) * ColourScale(vertex->properties[static_cast<std::size_t>(role_index[kRed + c])].type);
        if (!std::isfinite(x)) throw ImportError(file, where(), "vertex " + std::to_string(i) + " has a non-finite colour");
        cloud.colors[i][c] = static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));
      }
    }
  };
  constexpr std::uint64_t kMaxListLength = 1 << 16;
  if (*encoding == Encoding::kAscii) {
    AsciiCursor cursor(bytes, pos, line_number, file);
    for (const Element& e : elements) {
      const bool is_vertex = &e == vertex;
      for (std::uint64_t i = 0; i < e.count; ++i) {
        cursor.NextLine();
        if (!is_vertex) continue;  // one instance per line: other elements are skipped whole
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          if (e.properties[k].list) {
            const double n = cursor.Read("a list count");
            if (!(n >= 0 && n <= static_cast<double>(kMaxListLength))) throw ImportError(file, std::to_string(cursor.line()), "bad list length");
            for (int j = 0; j < static_cast<int>(n); ++j) cursor.Read("a list value");
            continue;
          }
          values[k] = cursor.Read(e.properties[k].name.c_str());
        }
        store(static_cast<std::size_t>(i), 0, cursor.line());
      }
      if (is_vertex) break;  // everything needed is read
    }
  } else {
    BinaryCursor cursor(bytes, pos, *encoding == Encoding::kBig, file);
    for (const Element& e : elements) {
      const bool is_vertex = &e == vertex;
      for (std::uint64_t i = 0; i < e.count; ++i) {
        const std::size_t at = cursor.pos();
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& p = e.properties[k];
          if (p.list) {
            const double n = cursor.Read(p.count_type, "a list count");
            if (!(n >= 0 && n <= static_cast<double>(kMaxListLength)))
              throw ImportError(file, "byte " + std::to_string(cursor.pos()), "bad list length " + std::to_string(n));
            cursor.Skip(static_cast<std::uint64_t>(n) * ScalarBytes(p.type), "a list");
          } else if (is_vertex) {
            values[k] = cursor.Read(p.type, "a vertex");
          } else {
            cursor.Skip(ScalarBytes(p.type), ("element " + e.name).c_str());
          }
        }
        if (is_vertex) store(static_cast<std::size_t>(i), at, 0);
      }
      if (is_vertex) break;
    }
  }
  return cloud;
}

PointCloud ReadPlyFile(const std::string& path, const PlyReadOptions& options) {
  const std::string bytes = ReadFileBytes(path);
  return ParsePly(bytes, path, options);
}

std::string PlyBytes(const PointCloud& cloud) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment wavanim\nelement vertex " + std::to_string(cloud.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  if (cloud.has_normals()) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (cloud.has_colors()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "end_header\n";
  const std::size_t stride = 12 + (cloud.has_normals() ? 12 : 0) + (cloud.has_colors() ? 3 : 0);
  const std::size_t header = out.size();
  out.resize(header + stride * cloud.size());
  char* p = out.data() + header;
  static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::memcpy(p, &cloud.positions[i], 12), p += 12;
    if (cloud.has_normals()) std::memcpy(p, &cloud.normals[i], 12), p += 12;
    if (cloud.has_colors()) std::memcpy(p, cloud.colors[i].data(), 3), p += 3;
  }
  return out;
}

}  // namespace wavanim::capture
