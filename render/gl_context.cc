#include "render/gl_context.h"

#include <dlfcn.h>
#include <link.h>

// Only for the declarations: the functions are called through pointers from
// dlopen (OsMesa() below), so the executable has no NEEDED entry for libOSMesa.
#include <GL/osmesa.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "render/gl.h"
#include "sim/error.h"

#ifndef FATHOM_OSMESA_SONAME
#error "FATHOM_OSMESA_SONAME (the soname of libOSMesa, e.g. libOSMesa.so.8) is set by render/CMakeLists.txt"
#endif

namespace fathom::render {

namespace {

// The four functions of libOSMesa fathom calls; every OpenGL function comes
// through get_proc_address (gl::Load).
struct OsMesaApi {
  decltype(&OSMesaCreateContextAttribs) create_context_attribs;
  decltype(&OSMesaMakeCurrent) make_current;
  decltype(&OSMesaDestroyContext) destroy_context;
  decltype(&OSMesaGetProcAddress) get_proc_address;
};

// libOSMesa (and through it libLLVM, ~450k relocations, ~60 ms) is loaded on
// the first context, not when fathom starts: a run, sweep or plot that draws no
// frame never loads it. Found by its soname on the loader's usual path
// (LD_LIBRARY_PATH, the system's directories), kept loaded to the end of the process.
// A library that is missing or is not OSMesa is an InputError saying which file and why;
// a failed load is tried again by the next context.
const OsMesaApi& OsMesa() {
  static const OsMesaApi api = [] {
    const std::string what = std::string(FATHOM_OSMESA_SONAME) +
                             " (Mesa's off-screen OpenGL, which fathom draws frames with; Debian: libosmesa6)";
    void* lib = dlopen(FATHOM_OSMESA_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!lib) throw InputError("cannot load " + what + ": " + dlerror());
    std::string path = FATHOM_OSMESA_SONAME;
    const link_map* map = nullptr;
    if (dlinfo(lib, RTLD_DI_LINKMAP, &map) == 0 && map && map->l_name && *map->l_name) path = map->l_name;
    const auto get = [&](auto& fn, const char* name) {
      dlerror();
      void* sym = dlsym(lib, name);
      if (!sym) {
        const char* err = dlerror();
        const std::string reason = err ? std::string(" (") + err + ")" : std::string();  // before dlclose frees it
        dlclose(lib);
        throw InputError("cannot use " + path + " as " + what + ": it has no " + name + reason);
      }
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(sym);
    };
    OsMesaApi a{};
    get(a.create_context_attribs, "OSMesaCreateContextAttribs");
    get(a.make_current, "OSMesaMakeCurrent");
    get(a.destroy_context, "OSMesaDestroyContext");
    get(a.get_proc_address, "OSMesaGetProcAddress");
    return a;
  }();
  return api;
}

}  // namespace

namespace gl {
#define FATHOM_GL_DEFINE(type, name) type name = nullptr;
FATHOM_GL_FUNCTIONS(FATHOM_GL_DEFINE)
#undef FATHOM_GL_DEFINE

void Load() {
#define FATHOM_GL_LOAD(type, name)                                                          \
  name = reinterpret_cast<type>(OsMesa().get_proc_address("gl" #name));                         \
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
  OSMesaContext ctx = OsMesa().create_context_attribs(attribs, nullptr);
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
  if (ctx_) OsMesa().destroy_context(static_cast<OSMesaContext>(ctx_));
}

void GlContext::MakeCurrent() {
  if (!OsMesa().make_current(static_cast<OSMesaContext>(ctx_), token_buffer_.data(), GL_UNSIGNED_BYTE, kToken, kToken))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

}  // namespace fathom::render
