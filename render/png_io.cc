#include "render/png_io.h"

#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "sim/error.h"

namespace fathom::render {

namespace {
struct File {
  FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};
[[noreturn]] void PngError(png_structp png, png_const_charp msg) {
  std::string* where = static_cast<std::string*>(png_get_error_ptr(png));
  *where = msg ? msg : "libpng error";
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}
}  // namespace

void WritePng(const std::string& path, int width, int height, const uint8_t* rgba, bool bottom_up,
              const PngOptions& options) {
  const std::string tmp = path + ".tmp";
  File file;
  file.f = std::fopen(tmp.c_str(), "wb");
  if (!file.f) throw OutputError(path + ": cannot write " + tmp + ": " + std::strerror(errno));
  // Any failure below: drop the temporary, name the file and the reason.
  const auto fail = [&](const std::string& why) {
    if (file.f) std::fclose(file.f);
    file.f = nullptr;
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot write " + tmp + ": " + why);
  };
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    fail("out of memory");
  }
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) {
    const int src = bottom_up ? height - 1 - y : y;
    rows[y] = const_cast<png_bytep>(rgba + static_cast<size_t>(src) * width * 4);
  }
  errno = 0;
  if (setjmp(png_jmpbuf(png))) {
    const int err = errno;
    png_destroy_write_struct(&png, &info);
    fail(err ? std::string(std::strerror(err)) : error);
  }
  png_init_io(png, file.f);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, options.level);
  png_set_compression_strategy(png, options.rle ? Z_RLE : Z_DEFAULT_STRATEGY);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, options.filter_sub ? PNG_FILTER_SUB : PNG_FILTER_NONE);
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER);  // the input has a fourth byte per pixel: drop it
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.f) != 0 || std::ferror(file.f)) fail(std::strerror(errno ? errno : EIO));
  const int rc = std::fclose(file.f);
  file.f = nullptr;
  if (rc != 0) fail(std::strerror(errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot replace the file by " + tmp + ": " + std::strerror(err));
  }
}

std::vector<uint8_t> ReadPngRgb(const std::string& path, int* width, int* height) {
  File file;
  file.f = std::fopen(path.c_str(), "rb");
  if (!file.f) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("cannot read " + path + ": out of memory");
  }
  std::vector<uint8_t> out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("cannot read " + path + ": " + error);
  }
  png_init_io(png, file.f);
  png_read_info(png, info);
  const int w = static_cast<int>(png_get_image_width(png, info));
  const int h = static_cast<int>(png_get_image_height(png, info));
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("cannot read " + path + ": unexpected PNG layout");
  }
  out.resize(static_cast<size_t>(w) * h * 3);
  std::vector<png_bytep> rows(static_cast<size_t>(h));
  for (int y = 0; y < h; ++y) rows[y] = out.data() + static_cast<size_t>(y) * w * 3;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  *width = w;
  *height = h;
  return out;
}

}  // namespace fathom::render
