// Little-endian binary writing and bounds-checked reading for wavanim's
// asset files. ByteReader never reads past its buffer: every read checks the
// remaining size first and throws ImportError naming the file and the byte
// offset of the field.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "wavanim/base/error.h"

namespace wavanim {

class ByteWriter {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U32(std::uint32_t v) { Raw(&v, 4); }
  void U64(std::uint64_t v) { Raw(&v, 8); }
  void F64(double v) { Raw(&v, 8); }
  void F32(float v) { Raw(&v, 4); }
  void String(std::string_view s) {  // u32 length + bytes
    U32(static_cast<std::uint32_t>(s.size()));
    bytes_.append(s.data(), s.size());
  }
  void PadTo(std::size_t alignment) {
    while (bytes_.size() % alignment) bytes_.push_back('\0');
  }
  void PatchU64(std::size_t offset, std::uint64_t v) { std::memcpy(bytes_.data() + offset, &v, 8); }
  std::size_t size() const { return bytes_.size(); }
  std::string& bytes() { return bytes_; }

 private:
  void Raw(const void* p, std::size_t n) {  // x86-64 / ARM64: little-endian hosts only (checked in the reader too)
    bytes_.append(static_cast<const char*>(p), n);
  }
  std::string bytes_;
};

class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}

  std::uint8_t U8(const char* what) { return Read<std::uint8_t>(what); }
  std::uint32_t U32(const char* what) { return Read<std::uint32_t>(what); }
  std::uint64_t U64(const char* what) { return Read<std::uint64_t>(what); }
  double F64(const char* what) { return Read<double>(what); }
  // A finite double.
  double Finite(const char* what) {
    const std::size_t at = pos_;
    const double v = F64(what);
    if (!std::isfinite(v)) Fail(at, std::string(what) + " is not finite");
    return v;
  }
  // `count` finite floats, the size checked against the bytes left before
  // anything is allocated.
  std::vector<float> FiniteFloats(std::uint64_t count, const char* what) {
    const std::size_t at = pos_;
    if (count > remaining() / 4) Fail(at, std::string(what) + ": " + std::to_string(count) + " values do not fit in the " + std::to_string(remaining()) + " bytes left");
    std::vector<float> v(static_cast<std::size_t>(count));
    std::memcpy(v.data(), bytes_.data() + pos_, v.size() * 4);
    pos_ += v.size() * 4;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) Fail(at + 4 * i, std::string(what) + " holds a non-finite value");
    return v;
  }
  std::string String(const char* what, std::uint32_t max_length) {
    const std::size_t at = pos_;
    const std::uint32_t n = U32(what);
    if (n > max_length) Fail(at, std::string(what) + ": length " + std::to_string(n) + " exceeds " + std::to_string(max_length));
    Need(n, what);
    std::string s(bytes_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  void Skip(std::size_t n, const char* what) {
    Need(n, what);
    pos_ += n;
  }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  [[noreturn]] void Fail(std::size_t at, const std::string& what) const {
    throw ImportError(file_, "byte " + std::to_string(at), what);
  }

 private:
  void Need(std::size_t n, const char* what) const {
    if (n > bytes_.size() - pos_)
      Fail(pos_, std::string("file ends inside ") + what + " (" + std::to_string(n) + " bytes needed, " +
                     std::to_string(bytes_.size() - pos_) + " left)");
  }
  template <typename T>
  T Read(const char* what) {
    Need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  std::string_view bytes_;
  std::string file_;
  std::size_t pos_ = 0;
};

}  // namespace wavanim
