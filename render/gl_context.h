// An off-screen OpenGL core context on OSMesa (Mesa's software rasterizer,
// llvmpipe): no display, no GPU, no window system. The context renders into
// framebuffer objects (render/framebuffer.h); OSMesa's own buffer is a token
// 16x16 one that only makes the context current.
#ifndef FATHOM_RENDER_GL_CONTEXT_H_
#define FATHOM_RENDER_GL_CONTEXT_H_

#include <string>
#include <vector>

namespace fathom::render {

class GlContext {
 public:
  // Creates a core-profile context of at least OpenGL 3.3 and makes it current
  // on the calling thread. Throws std::runtime_error saying what failed.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread (it is after construction).
  void MakeCurrent();
  const std::string& version() const { return version_; }    // e.g. "4.5 (Core Profile) Mesa 22.3.6"
  const std::string& renderer() const { return renderer_; }  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  int max_samples() const { return max_samples_; }

 private:
  void* ctx_ = nullptr;  // OSMesaContext
  std::vector<unsigned char> token_buffer_;
  std::string version_, renderer_;
  int max_samples_ = 0;
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_GL_CONTEXT_H_
