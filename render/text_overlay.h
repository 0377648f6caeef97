// The frame's overlay: a few lines of text (time, speed, heading, cross-track
// error) in a translucent panel at the top-left corner, drawn with a real
// TrueType font (stb_truetype; DejaVu Sans Mono from Debian's fonts-dejavu-core
// by default, $FATHOM_FONT to choose another).
#ifndef FATHOM_RENDER_TEXT_OVERLAY_H_
#define FATHOM_RENDER_TEXT_OVERLAY_H_

#include <memory>
#include <string>
#include <vector>

#include "render/gl_program.h"

namespace fathom::render {

// $FATHOM_FONT if set, else the first DejaVu font found; "" if none is.
std::string DefaultFontPath();

class TextOverlay {
 public:
  // Bakes printable ASCII at `pixel_height` px into an atlas. Throws
  // InputError naming the file if it cannot be read or is not a TrueType font.
  TextOverlay(const std::string& font_path, float pixel_height);
  ~TextOverlay();

  // Draws on the bound framebuffer (width x height px); blending on, depth test off.
  void Draw(const std::vector<std::string>& lines, int width, int height);
  float TextWidth(const std::string& s) const;  // px
  float line_height() const { return line_height_; }

 private:
  struct Glyphs;
  std::unique_ptr<Glyphs> glyphs_;
  float pixel_height_, line_height_ = 0, ascent_ = 0;
  GLuint atlas_ = 0;
  int atlas_w_ = 512, atlas_h_ = 512;
  GlProgram program_;
  GlVertexArray quads_;
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_TEXT_OVERLAY_H_
