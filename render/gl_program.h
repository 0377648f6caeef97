// A linked GLSL program with its uniforms looked up by name, and the RAII
// handles the scene keeps (buffers, vertex arrays, textures).
#ifndef FATHOM_RENDER_GL_PROGRAM_H_
#define FATHOM_RENDER_GL_PROGRAM_H_

#include <Eigen/Dense>
#include <map>
#include <cstdint>
#include <string>
#include <vector>

#include "render/gl.h"

namespace fathom::render {

class GlProgram {
 public:
  GlProgram() = default;
  // Compiles and links; throws std::runtime_error with the compiler's log and `name`.
  GlProgram(const std::string& name, const std::string& vs, const std::string& fs, const std::string& gs = "");
  ~GlProgram();
  GlProgram(GlProgram&& o) noexcept { *this = std::move(o); }
  GlProgram& operator=(GlProgram&& o) noexcept;
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void Use() const { gl::UseProgram(id_); }
  // Uniform setters on the program in use; unknown (or optimised away) names are ignored.
  void Set(const char* name, int v);
  void Set(const char* name, float v);
  void Set(const char* name, const Eigen::Vector2f& v);
  void Set(const char* name, const Eigen::Vector3f& v);
  void Set(const char* name, const Eigen::Vector4f& v);
  void Set(const char* name, const Eigen::Matrix4f& m);

 private:
  GLint Location(const char* name);
  GLuint id_ = 0;
  std::map<std::string, GLint> locations_;
};

// A vertex array with one vertex buffer.
struct GlVertexArray {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;    // vertices
  GLsizei indices = 0;  // > 0: drawn indexed
  GlVertexArray();
  ~GlVertexArray();
  GlVertexArray(const GlVertexArray&) = delete;
  GlVertexArray& operator=(const GlVertexArray&) = delete;
  // Replaces the data (GL_DYNAMIC_DRAW if `dynamic`).
  void Upload(const void* data, size_t bytes, GLsizei vertices, bool dynamic = false);
  // Float or normalised-byte attribute `index` of `size` components at `offset` within `stride` bytes.
  void Attribute(GLuint index, GLint size, GLenum type, GLsizei stride, size_t offset);
  // Triangle (or line) indices into the vertices; the array is then drawn indexed.
  void UploadIndices(const std::vector<uint32_t>& idx);
  // Binds and draws everything (indexed if it has indices).
  void Draw(GLenum mode) const;
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_GL_PROGRAM_H_
