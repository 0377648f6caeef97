#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <sstream>
#include <stdexcept>

#include "render/gl.h"

namespace fathom::render {

namespace gl {
#define FATHOM_GL_DEFINE(type, name) type name = nullptr;
FATHOM_GL_FUNCTIONS(FATHOM_GL_DEFINE)
#undef FATHOM_GL_DEFINE

void Load() {
#define FATHOM_GL_LOAD(type, name)                                                          \
  name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name));                         \
  if (!name) throw std::runtime_error("OSMesa does not provide gl" #name " (OpenGL 3.3 core needed)");
  FATHOM_GL_FUNCTIONS(FATHOM_GL_LOAD)
#undef FATHOM_GL_LOAD
}

void Check(const char* what) {
  const GLenum e = GetError();
  if (e == GL_NO_ERROR) return;
  std::ostringstream m;
  m << what << ": OpenGL error 0x" << std::hex << e;
  throw std::runtime_error(m.str());
}
}  // namespace gl

namespace {
constexpr int kToken = 16;
}

GlContext::GlContext() : token_buffer_(kToken * kToken * 4) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx)
    throw std::runtime_error(
        "cannot create an OpenGL 3.3 core context with OSMesa: fathom render needs Mesa's libOSMesa "
        "with the llvmpipe driver (Debian: libosmesa6)");
  ctx_ = ctx;
  MakeCurrent();
  gl::Load();
  const auto str = [](GLenum name) {
    const GLubyte* s = gl::GetString(name);
    return std::string(s ? reinterpret_cast<const char*>(s) : "");
  };
  version_ = str(GL_VERSION);
  renderer_ = str(GL_RENDERER);
  gl::GetIntegerv(GL_MAX_SAMPLES, &max_samples_);
  gl::Check("creating the OpenGL context");
}

GlContext::~GlContext() {
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void GlContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), token_buffer_.data(), GL_UNSIGNED_BYTE, kToken, kToken))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

}  // namespace fathom::render
