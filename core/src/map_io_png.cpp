// PNG and binary PGM decoding to grey images, and the PNG map loader.
#include <png.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "bigha/core/map_io.hpp"
#include "map_io_internal.hpp"

namespace bigha {
using namespace map_io_detail;

// ---------------------------------------------------------------------------------------------
// PNG decoding. libpng reports errors by longjmp, so decode_png is plain C-style code: nothing with
// a destructor lives in its frame or in the callbacks it runs, and its resources are released
// explicitly on both paths.

namespace {

struct PngDecodeContext {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
  char message[256] = {};
  unsigned char* pixels = nullptr;  // malloc'ed, rowbytes * height; the caller frees it
  png_bytep* rows = nullptr;        // malloc'ed, freed by decode_png
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  std::size_t rowbytes = 0;
  int channels = 0;
};

void png_read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* ctx = static_cast<PngDecodeContext*>(png_get_io_ptr(png));
  if (ctx->size - ctx->pos < count) png_error(png, "file is truncated");
  std::memcpy(out, ctx->data + ctx->pos, count);
  ctx->pos += count;
}

void png_error_to_context(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<PngDecodeContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->message, sizeof ctx->message, "%s", message);
  png_longjmp(png, 1);
}

void png_ignore_warning(png_structp, png_const_charp) {}

// Decodes ctx->data to 8-bit samples, 1 to 4 channels. Returns false with ctx->message on failure.
bool decode_png(PngDecodeContext* ctx) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, ctx, png_error_to_context, png_ignore_warning);
  if (png == nullptr) {
    std::snprintf(ctx->message, sizeof ctx->message, "cannot create the PNG decoder");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(ctx->message, sizeof ctx->message, "cannot create the PNG decoder");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::free(ctx->rows);
    std::free(ctx->pixels);
    ctx->rows = nullptr;
    ctx->pixels = nullptr;
    return false;
  }
  png_set_read_fn(png, ctx, png_read_from_memory);
  png_set_user_limits(png, kMaxMapSide, kMaxMapSide);
  png_read_info(png, info);
  int bit_depth = 0;
  int color_type = 0;
  png_get_IHDR(png, info, &ctx->width, &ctx->height, &bit_depth, &color_type, nullptr, nullptr, nullptr);
  // Deflate expands at most 1032:1, so a file this short cannot hold all the rows its header
  // announces: refuse it before allocating them (a 100-byte file claimed 1.6 GB; found by fuzz/fuzz_png).
  const std::size_t raw_rowbytes = png_get_rowbytes(png, info);
  if (raw_rowbytes > 1 && ctx->height * (raw_rowbytes - 1) / 1032 > ctx->size) {
    png_error(png, "file is truncated (too short for the image size in its header)");
  }
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);  // transparency as an alpha channel
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (bit_depth == 16) png_set_strip_16(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  ctx->channels = png_get_channels(png, info);
  ctx->rowbytes = png_get_rowbytes(png, info);
  if (ctx->channels < 1 || ctx->channels > 4 || ctx->rowbytes != ctx->width * static_cast<std::size_t>(ctx->channels)) {
    png_error(png, "unexpected sample layout after conversion to 8 bits");
  }
  ctx->pixels = static_cast<unsigned char*>(std::malloc(ctx->rowbytes * ctx->height));
  ctx->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * ctx->height));
  if (ctx->pixels == nullptr || ctx->rows == nullptr) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < ctx->height; ++y) ctx->rows[y] = ctx->pixels + y * ctx->rowbytes;
  png_read_image(png, ctx->rows);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::free(ctx->rows);
  ctx->rows = nullptr;
  return true;
}

struct MallocFree {
  void operator()(unsigned char* p) const { std::free(p); }
};

}  // namespace

namespace map_io_detail {

bool has_png_signature(std::string_view data) {
  return data.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, 8) == 0;
}

GreyImage decode_png_grey(const std::string& path, const std::string& data) {
  if (!has_png_signature(data)) fail(path, "not a PNG file (bad signature)");
  PngDecodeContext ctx;
  ctx.data = reinterpret_cast<const unsigned char*>(data.data());
  ctx.size = data.size();
  if (!decode_png(&ctx)) fail(path, std::string("invalid PNG: ") + ctx.message);
  const std::unique_ptr<unsigned char, MallocFree> pixels(ctx.pixels);

  GreyImage image;
  image.width = static_cast<int>(ctx.width);
  image.height = static_cast<int>(ctx.height);
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
  image.pixels.resize(count);
  const int ch = ctx.channels;
  const bool has_alpha = ch == 2 || ch == 4;
  if (has_alpha) image.alpha.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = pixels.get() + i * ch;
    if (ch <= 2) {
      image.pixels[i] = p[0];
    } else {
      image.pixels[i] = static_cast<uint8_t>((299u * p[0] + 587u * p[1] + 114u * p[2] + 500u) / 1000u);
    }
    if (has_alpha) image.alpha[i] = p[ch - 1];
  }
  return image;
}

// ---------------------------------------------------------------------------------------------
// PGM

bool has_pgm_signature(std::string_view data) { return data.size() >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2'); }

GreyImage decode_pgm_grey(const std::string& path, const std::string& data) {
  if (data.size() >= 2 && data[0] == 'P' && data[1] == '2') {
    fail(path, "ASCII PGM (P2) is not supported; save it as binary PGM (P5)");
  }
  if (data.size() < 2 || data[0] != 'P' || data[1] != '5') fail(path, "not a binary PGM file (expected magic 'P5')");
  std::size_t pos = 2;
  auto next_token = [&](const char* what) -> long long {
    while (pos < data.size()) {
      if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else {
        break;
      }
    }
    const std::size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    if (start == pos) fail(path, std::string("PGM header: missing or bad ") + what);
    const auto value = parse_number<long long>(std::string_view(data).substr(start, pos - start));
    if (!value) fail(path, std::string("PGM header: bad ") + what);
    return *value;
  };
  const long long width = next_token("width");
  const long long height = next_token("height");
  const long long maxval = next_token("maxval");
  check_side(path, "width", width);
  check_side(path, "height", height);
  if (maxval < 1 || maxval > 65535) fail(path, "PGM header: maxval " + std::to_string(maxval) + " is out of range");
  if (maxval > 255) fail(path, "16-bit PGM (maxval " + std::to_string(maxval) + ") is not supported; use 8 bits");
  if (pos >= data.size() || !std::isspace(static_cast<unsigned char>(data[pos]))) {
    fail(path, "PGM header: expected one whitespace character after maxval");
  }
  ++pos;
  const std::size_t count = static_cast<std::size_t>(width) * height;
  if (data.size() - pos < count) {
    fail(path, "truncated: " + std::to_string(width) + " x " + std::to_string(height) + " PGM needs " +
                   std::to_string(count) + " bytes of pixels, file holds " + std::to_string(data.size() - pos));
  }
  GreyImage image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.pixels.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const long long v = std::min<long long>(static_cast<unsigned char>(data[pos + i]), maxval);
    image.pixels[i] = static_cast<uint8_t>((v * 255 + maxval / 2) / maxval);
  }
  return image;
}

}  // namespace map_io_detail

GreyImage read_png_grey(const std::string& path) { return decode_png_grey(path, read_file(path)); }

GreyImage read_pgm_grey(const std::string& path) { return decode_pgm_grey(path, read_file(path)); }

GridMap load_png_map(const std::string& path, double resolution_m, int free_threshold) {
  check_resolution(path, resolution_m);
  if (free_threshold < 0 || free_threshold > 256) {
    fail(path, "free threshold must be 0 to 256, got " + std::to_string(free_threshold));
  }
  return grid_from_grey(read_png_grey(path), resolution_m, free_threshold);
}

}  // namespace bigha
