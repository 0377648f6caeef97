// PNG files of rendered frames (libpng). Frames are written fast rather than
// small: zlib level 1, the "sub" filter only, Z_RLE, which on rendered frames
// takes a few milliseconds at 1280x720 and gives files within ~1.5x of the
// slowest settings.
#ifndef FATHOM_RENDER_PNG_IO_H_
#define FATHOM_RENDER_PNG_IO_H_

#include <cstdint>
#include <string>
#include <vector>

namespace fathom::render {

struct PngOptions {
  int level = 1;              // zlib 0-9
  bool filter_sub = true;     // false: no filter
  bool rle = true;            // Z_RLE strategy (else Z_DEFAULT_STRATEGY)
};

// Writes width x height RGBA pixels (alpha dropped) as an 8-bit RGB PNG.
// `bottom_up`: the first row in memory is the image's bottom one (OpenGL's
// order). The image goes to `path`.tmp, renamed to `path` once every byte is
// written and the file closed: a reader (or a crash) never leaves half a PNG
// under its name. Throws fathom::OutputError naming the file and the OS error
// (the temporary removed, an earlier `path` untouched).
void WritePng(const std::string& path, int width, int height, const uint8_t* rgba, bool bottom_up,
              const PngOptions& options = {});

// Reads an 8-bit RGB or RGBA PNG into top-down RGB rows (tests, tools).
// Throws std::runtime_error naming the file on failure.
std::vector<uint8_t> ReadPngRgb(const std::string& path, int* width, int* height);

}  // namespace fathom::render

#endif  // FATHOM_RENDER_PNG_IO_H_
