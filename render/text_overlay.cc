#include "render/text_overlay.h"

// The one copy of stb_truetype's implementation in fathom_render (plot.cc uses it too).
#define STB_TRUETYPE_IMPLEMENTATION
#include <stb/stb_truetype.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/shaders.h"
#include "sim/error.h"

namespace fathom::render {

namespace {
constexpr int kFirst = 32, kCount = 95;  // printable ASCII

struct QuadVertex {
  float px[2];
  float uv[2];
  uint8_t rgba[4];
};
}  // namespace

struct TextOverlay::Glyphs {
  std::vector<unsigned char> ttf;
  stbtt_packedchar chars[kCount];
};

std::string DefaultFontPath() {
  if (const char* env = std::getenv("FATHOM_FONT"); env && *env) return env;
  for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
                        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"})
    if (std::filesystem::is_regular_file(p)) return p;
  return "";
}

TextOverlay::TextOverlay(const std::string& font_path, float pixel_height)
    : glyphs_(std::make_unique<Glyphs>()), pixel_height_(pixel_height) {
  std::ifstream in(font_path, std::ios::binary);
  if (!in) throw InputError(font_path, 0, "cannot read the overlay font (set FATHOM_FONT to a .ttf file)");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  glyphs_->ttf.assign(data.begin(), data.end());
  stbtt_fontinfo info;
  if (glyphs_->ttf.size() < 12 || !stbtt_InitFont(&info, glyphs_->ttf.data(), 0))
    throw InputError(font_path, 0, "not a TrueType font");
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&info, &ascent, &descent, &gap);
  const float scale = stbtt_ScaleForPixelHeight(&info, pixel_height);
  line_height_ = (ascent - descent + gap) * scale;
  ascent_ = ascent * scale;

  std::vector<unsigned char> bitmap;
  for (;;) {  // grow the atlas until every glyph fits
    bitmap.assign(static_cast<size_t>(atlas_w_) * atlas_h_, 0);
    stbtt_pack_context pc{};
    stbtt_PackBegin(&pc, bitmap.data(), atlas_w_, atlas_h_, 0, 1, nullptr);
    stbtt_PackSetOversampling(&pc, 2, 1);
    const int ok = stbtt_PackFontRange(&pc, glyphs_->ttf.data(), 0, pixel_height, kFirst, kCount, glyphs_->chars);
    stbtt_PackEnd(&pc);
    if (ok) break;
    if (atlas_w_ >= 4096) throw InputError(font_path, 0, "the overlay font does not fit a 4096 px atlas");
    atlas_w_ *= 2;
    atlas_h_ *= 2;
  }
  gl::GenTextures(1, &atlas_);
  gl::BindTexture(GL_TEXTURE_2D, atlas_);
  gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas_w_, atlas_h_, 0, GL_RED, GL_UNSIGNED_BYTE, bitmap.data());
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  program_ = GlProgram("overlay", shaders::kOverlayVs, shaders::kOverlayFs);
  const GLsizei stride = sizeof(QuadVertex);
  quads_.Upload(nullptr, 0, 0, true);
  quads_.Attribute(0, 2, GL_FLOAT, stride, offsetof(QuadVertex, px));
  quads_.Attribute(1, 2, GL_FLOAT, stride, offsetof(QuadVertex, uv));
  quads_.Attribute(2, 4, GL_UNSIGNED_BYTE, stride, offsetof(QuadVertex, rgba));
  gl::Check("baking the overlay font");
}

TextOverlay::~TextOverlay() {
  if (atlas_) gl::DeleteTextures(1, &atlas_);
}

float TextOverlay::TextWidth(const std::string& s) const {
  float w = 0;
  for (unsigned char c : s)
    if (c >= kFirst && c < kFirst + kCount) w += glyphs_->chars[c - kFirst].xadvance;
  return w;
}

void TextOverlay::Draw(const std::vector<std::string>& lines, int width, int height) {
  if (lines.empty()) return;
  std::vector<QuadVertex> v;
  const auto quad = [&](float x0, float y0, float x1, float y1, float s0, float t0, float s1, float t1,
                        const uint8_t* rgba) {
    const QuadVertex a{{x0, y0}, {s0, t0}, {rgba[0], rgba[1], rgba[2], rgba[3]}};
    const QuadVertex b{{x1, y0}, {s1, t0}, {rgba[0], rgba[1], rgba[2], rgba[3]}};
    const QuadVertex c{{x1, y1}, {s1, t1}, {rgba[0], rgba[1], rgba[2], rgba[3]}};
    const QuadVertex d{{x0, y1}, {s0, t1}, {rgba[0], rgba[1], rgba[2], rgba[3]}};
    v.insert(v.end(), {a, b, c, a, c, d});
  };
  const float pad = 0.5f * pixel_height_, margin = 0.6f * pixel_height_;
  float text_w = 0;
  for (const std::string& l : lines) text_w = std::max(text_w, TextWidth(l));
  const uint8_t panel[4] = {8, 20, 28, 150};
  quad(margin, margin, margin + text_w + 2 * pad, margin + lines.size() * line_height_ + 2 * pad, -1, -1, -1, -1,
       panel);
  const uint8_t ink[4] = {235, 245, 250, 255};
  for (size_t i = 0; i < lines.size(); ++i) {
    float x = margin + pad;
    float y = margin + pad + i * line_height_ + ascent_;  // baseline
    for (unsigned char c : lines[i]) {
      if (c < kFirst || c >= kFirst + kCount) c = '?';
      stbtt_aligned_quad q;
      stbtt_GetPackedQuad(glyphs_->chars, atlas_w_, atlas_h_, c - kFirst, &x, &y, &q, 0);
      if (c != ' ') quad(q.x0, q.y0, q.x1, q.y1, q.s0, q.t0, q.s1, q.t1, ink);
    }
  }
  quads_.Upload(v.data(), v.size() * sizeof(QuadVertex), static_cast<GLsizei>(v.size()), true);
  gl::Disable(GL_DEPTH_TEST);
  gl::Enable(GL_BLEND);
  gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  program_.Use();
  program_.Set("u_viewport", Eigen::Vector2f(static_cast<float>(width), static_cast<float>(height)));
  program_.Set("u_atlas", 0);
  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindTexture(GL_TEXTURE_2D, atlas_);
  gl::BindVertexArray(quads_.vao);
  gl::DrawArrays(GL_TRIANGLES, 0, quads_.count);
}

}  // namespace fathom::render
