// The residual images of the .wpcs stream (docs/format.md#wpcs): 8- and
// 16-bit grey PNG (libpng) for depths, JPEG (libjpeg-turbo) for colours.
// JPEG images of one stream share one set of tables, written once
// (libjpeg's abbreviated datastreams): the tables are ~600 bytes, as much
// as a small residual image itself.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace wavanim::capture {

struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> pixels;  // row-major; 8-bit images use 0..255
};

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major RGB
};

// Lossless; `bits` 8 or 16. Throws wavanim::Error on failure.
std::string EncodePng(const GreyImage& image, int bits);
// An empty string on success, else what is wrong; `max_pixels` bounds the
// allocation before decoding.
std::string DecodePng(std::string_view bytes, std::uint64_t max_pixels, GreyImage* out);

// A whole PNG or JPEG (a mesh's texture) as RGB, by its signature; an empty
// string on success, else what is wrong. `max_pixels` bounds the allocation.
std::string DecodeRgbImage(std::string_view bytes, std::uint64_t max_pixels, RgbImage* out);

class JpegEncoder {
 public:
  explicit JpegEncoder(int quality);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;
  const std::string& tables() const { return tables_; }   // the shared tables, once per stream
  std::string Encode(const RgbImage& image);              // an abbreviated image (no tables)

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::string tables_;
};

class JpegDecoder {
 public:
  JpegDecoder();
  ~JpegDecoder();
  JpegDecoder(const JpegDecoder&) = delete;
  JpegDecoder& operator=(const JpegDecoder&) = delete;
  std::string LoadTables(std::string_view tables);  // empty on success
  std::string Decode(std::string_view bytes, int width, int height, RgbImage* out);  // must be that size

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace wavanim::capture
