// The OpenGL 3.3 core functions the renderer uses, loaded once per process
// through OSMesaGetProcAddress (render/gl_context.cc). Call them as
// gl::Clear(...), gl::DrawArrays(...): the names drop the "gl" prefix.
#ifndef FATHOM_RENDER_GL_H_
#define FATHOM_RENDER_GL_H_

#include <GL/glcorearb.h>

// OpenGL 1.1 entry points glcorearb.h declares without pointer types.
typedef void(APIENTRYP FATHOM_PFNGLDRAWARRAYSPROC)(GLenum mode, GLint first, GLsizei count);
typedef void(APIENTRYP FATHOM_PFNGLDRAWELEMENTSPROC)(GLenum mode, GLsizei count, GLenum type, const void* indices);
typedef void(APIENTRYP FATHOM_PFNGLFLUSHPROC)(void);
typedef void(APIENTRYP FATHOM_PFNGLGENTEXTURESPROC)(GLsizei n, GLuint* textures);
typedef void(APIENTRYP FATHOM_PFNGLBINDTEXTUREPROC)(GLenum target, GLuint texture);
typedef void(APIENTRYP FATHOM_PFNGLDELETETEXTURESPROC)(GLsizei n, const GLuint* textures);

#define FATHOM_GL_FUNCTIONS(X)                                                   \
  X(PFNGLGETSTRINGPROC, GetString)                                               \
  X(PFNGLGETERRORPROC, GetError)                                                 \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                           \
  X(PFNGLENABLEPROC, Enable)                                                     \
  X(PFNGLDISABLEPROC, Disable)                                                   \
  X(PFNGLVIEWPORTPROC, Viewport)                                                 \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                             \
  X(PFNGLCLEARPROC, Clear)                                                       \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                               \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                               \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                               \
  X(PFNGLFINISHPROC, Finish)                                                     \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                             \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                           \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                             \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                             \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                             \
  X(PFNGLBUFFERDATAPROC, BufferData)                                             \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                       \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                   \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                   \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                             \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                           \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                   \
  X(PFNGLCREATESHADERPROC, CreateShader)                                         \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                         \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                       \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                           \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                 \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                         \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                       \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                         \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                           \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                         \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                               \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                             \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                       \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                             \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                               \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                               \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                               \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                               \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                               \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                 \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                                 \
  X(FATHOM_PFNGLDRAWARRAYSPROC, DrawArrays)                                      \
  X(FATHOM_PFNGLDRAWELEMENTSPROC, DrawElements)                                  \
  X(FATHOM_PFNGLFLUSHPROC, Flush)                                                \
  X(FATHOM_PFNGLGENTEXTURESPROC, GenTextures)                                           \
  X(FATHOM_PFNGLBINDTEXTUREPROC, BindTexture)                                           \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                             \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                       \
  X(PFNGLTEXPARAMETERFPROC, TexParameterf)                                       \
  X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap)                                     \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                       \
  X(FATHOM_PFNGLDELETETEXTURESPROC, DeleteTextures)                                     \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                   \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                   \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                             \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                   \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                     \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                                 \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                                 \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                           \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                           \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample)     \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

namespace fathom::render::gl {

#define FATHOM_GL_DECLARE(type, name) extern type name;
FATHOM_GL_FUNCTIONS(FATHOM_GL_DECLARE)
#undef FATHOM_GL_DECLARE

// Resolves every function above; throws std::runtime_error naming the first
// one the OpenGL implementation does not provide. Needs a current context.
void Load();

// Throws std::runtime_error("<what>: GL error 0x...") if glGetError reports one.
void Check(const char* what);

}  // namespace fathom::render::gl

#endif  // FATHOM_RENDER_GL_H_
