#include "wavanim/capture/image_codec.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <jpeglib.h>
#include <png.h>

#include "wavanim/base/error.h"

namespace wavanim::capture {

std::string EncodePng(const GreyImage& image, int bits) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = bits == 16 ? PNG_FORMAT_LINEAR_Y : PNG_FORMAT_GRAY;
  std::vector<std::uint8_t> bytes8;
  const void* buffer = image.pixels.data();
  if (bits != 16) {
    bytes8.resize(image.pixels.size());
    for (std::size_t i = 0; i < bytes8.size(); ++i) bytes8[i] = static_cast<std::uint8_t>(image.pixels[i]);
    buffer = bytes8.data();
  }
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, buffer, 0, nullptr)) throw Error(std::string("PNG encoding failed: ") + png.message);
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, buffer, 0, nullptr)) throw Error(std::string("PNG encoding failed: ") + png.message);
  out.resize(size);
  return out;
}

std::string DecodePng(std::string_view bytes, std::uint64_t max_pixels, GreyImage* out) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) return std::string("PNG: ") + png.message;
  if (static_cast<std::uint64_t>(png.width) * png.height > max_pixels) {
    png_image_free(&png);
    return "PNG of " + std::to_string(png.width) + " x " + std::to_string(png.height) + " pixels exceeds the " + std::to_string(max_pixels) + " expected";
  }
  const bool sixteen = (png.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  png.format = sixteen ? PNG_FORMAT_LINEAR_Y : PNG_FORMAT_GRAY;
  out->width = static_cast<int>(png.width);
  out->height = static_cast<int>(png.height);
  out->pixels.assign(static_cast<std::size_t>(png.width) * png.height, 0);
  bool ok;
  if (sixteen) {
    ok = png_image_finish_read(&png, nullptr, out->pixels.data(), 0, nullptr);
  } else {
    std::vector<std::uint8_t> b(out->pixels.size());
    ok = png_image_finish_read(&png, nullptr, b.data(), 0, nullptr);
    for (std::size_t i = 0; i < b.size(); ++i) out->pixels[i] = b[i];
  }
  if (!ok) return std::string("PNG: ") + png.message;
  return {};
}

namespace {

// libjpeg reports errors through error_exit, which must not return: jump
// back to the call, with the message kept.
struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void ErrorExit(j_common_ptr info) {
  ErrorManager* e = reinterpret_cast<ErrorManager*>(info->err);
  (*info->err->format_message)(info, e->message);
  std::longjmp(e->jump, 1);
}

void Silent(j_common_ptr, int) {}

// After a header is read: the image as RGB into `out` (sized to it).
void DecompressRgb(jpeg_decompress_struct* d, RgbImage* out) {
  d->out_color_space = JCS_RGB;
  jpeg_start_decompress(d);
  out->width = static_cast<int>(d->output_width), out->height = static_cast<int>(d->output_height);
  out->pixels.assign(static_cast<std::size_t>(d->output_width) * d->output_height * 3, 0);
  while (d->output_scanline < d->output_height) {
    JSAMPROW row = out->pixels.data() + static_cast<std::size_t>(d->output_scanline) * d->output_width * 3;
    jpeg_read_scanlines(d, &row, 1);
  }
  jpeg_finish_decompress(d);
}

}  // namespace

std::string DecodeRgbImage(std::string_view bytes, std::uint64_t max_pixels, RgbImage* out) {
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG", 4) == 0) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) return std::string("PNG: ") + png.message;
    if (static_cast<std::uint64_t>(png.width) * png.height > max_pixels) {
      png_image_free(&png);
      return "PNG of " + std::to_string(png.width) + " x " + std::to_string(png.height) + " pixels is too large";
    }
    png.format = PNG_FORMAT_RGB;
    out->width = static_cast<int>(png.width), out->height = static_cast<int>(png.height);
    out->pixels.assign(static_cast<std::size_t>(png.width) * png.height * 3, 0);
    if (!png_image_finish_read(&png, nullptr, out->pixels.data(), 0, nullptr)) return std::string("PNG: ") + png.message;
    return {};
  }
  if (bytes.size() < 4 || static_cast<unsigned char>(bytes[0]) != 0xff || static_cast<unsigned char>(bytes[1]) != 0xd8) return "neither PNG nor JPEG";
  jpeg_decompress_struct d;
  ErrorManager error;
  d.err = jpeg_std_error(&error.base);
  error.base.error_exit = ErrorExit;
  error.base.emit_message = Silent;
  if (setjmp(error.jump)) {
    jpeg_destroy_decompress(&d);
    return std::string("JPEG: ") + error.message;
  }
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  if (jpeg_read_header(&d, TRUE) != JPEG_HEADER_OK || static_cast<std::uint64_t>(d.image_width) * d.image_height > max_pixels) {
    jpeg_destroy_decompress(&d);
    return "JPEG: no image, or too large";
  }
  DecompressRgb(&d, out);
  jpeg_destroy_decompress(&d);
  return {};
}

struct JpegEncoder::State {
  jpeg_compress_struct info;
  ErrorManager error;
};

JpegEncoder::JpegEncoder(int quality) : state_(std::make_unique<State>()) {
  jpeg_compress_struct& c = state_->info;
  c.err = jpeg_std_error(&state_->error.base);
  state_->error.base.error_exit = ErrorExit;
  if (setjmp(state_->error.jump)) throw Error(std::string("JPEG: ") + state_->error.message);
  jpeg_create_compress(&c);
  c.image_width = 8, c.image_height = 8, c.input_components = 3, c.in_color_space = JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &buffer, &size);
  jpeg_write_tables(&c);
  tables_.assign(reinterpret_cast<const char*>(buffer), size);
  std::free(buffer);
}

JpegEncoder::~JpegEncoder() { jpeg_destroy_compress(&state_->info); }

std::string JpegEncoder::Encode(const RgbImage& image) {
  jpeg_compress_struct& c = state_->info;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  if (setjmp(state_->error.jump)) {
    std::free(buffer);
    throw Error(std::string("JPEG: ") + state_->error.message);
  }
  jpeg_mem_dest(&c, &buffer, &size);
  c.image_width = static_cast<JDIMENSION>(image.width);
  c.image_height = static_cast<JDIMENSION>(image.height);
  jpeg_suppress_tables(&c, TRUE);  // the stream's shared tables stand for them
  jpeg_start_compress(&c, FALSE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.pixels.data() + static_cast<std::size_t>(c.next_scanline) * image.width * 3);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  std::string out(reinterpret_cast<const char*>(buffer), size);
  std::free(buffer);
  return out;
}

struct JpegDecoder::State {
  jpeg_decompress_struct info;
  ErrorManager error;
};

JpegDecoder::JpegDecoder() : state_(std::make_unique<State>()) {
  state_->info.err = jpeg_std_error(&state_->error.base);
  state_->error.base.error_exit = ErrorExit;
  state_->error.base.emit_message = Silent;  // warnings (corrupt data) become errors below where they matter
  jpeg_create_decompress(&state_->info);
}

JpegDecoder::~JpegDecoder() { jpeg_destroy_decompress(&state_->info); }

std::string JpegDecoder::LoadTables(std::string_view tables) {
  jpeg_decompress_struct& d = state_->info;
  if (setjmp(state_->error.jump)) {
    jpeg_abort_decompress(&d);
    return std::string("JPEG tables: ") + state_->error.message;
  }
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(tables.data()), static_cast<unsigned long>(tables.size()));
  if (jpeg_read_header(&d, FALSE) != JPEG_HEADER_TABLES_ONLY) {
    jpeg_abort_decompress(&d);
    return "JPEG tables: not a tables-only datastream";
  }
  return {};
}

std::string JpegDecoder::Decode(std::string_view bytes, int width, int height, RgbImage* out) {
  jpeg_decompress_struct& d = state_->info;
  if (setjmp(state_->error.jump)) {
    jpeg_abort_decompress(&d);
    return std::string("JPEG: ") + state_->error.message;
  }
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  if (jpeg_read_header(&d, TRUE) != JPEG_HEADER_OK) {
    jpeg_abort_decompress(&d);
    return "JPEG: no image";
  }
  if (static_cast<int>(d.image_width) != width || static_cast<int>(d.image_height) != height || d.num_components != 3) {
    jpeg_abort_decompress(&d);
    return "JPEG: image of " + std::to_string(d.image_width) + " x " + std::to_string(d.image_height) + " where " + std::to_string(width) + " x " +
           std::to_string(height) + " RGB was expected";
  }
  DecompressRgb(&d, out);
  return {};
}

}  // namespace wavanim::capture
