#include "render/gl_program.h"

#include <stdexcept>
#include <utility>
#include <vector>

namespace fathom::render {

namespace {
GLuint Compile(const std::string& name, GLenum kind, const std::string& src) {
  const GLuint s = gl::CreateShader(kind);
  const char* p = src.c_str();
  gl::ShaderSource(s, 1, &p, nullptr);
  gl::CompileShader(s);
  GLint ok = 0;
  gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl::GetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(static_cast<size_t>(n) + 1, '\0');
    gl::GetShaderInfoLog(s, n, nullptr, log.data());
    gl::DeleteShader(s);
    const char* what = kind == GL_VERTEX_SHADER ? "vertex" : kind == GL_FRAGMENT_SHADER ? "fragment" : "geometry";
    throw std::runtime_error("shader '" + name + "' (" + what + ") does not compile: " + log.data());
  }
  return s;
}
}  // namespace

GlProgram::GlProgram(const std::string& name, const std::string& vs, const std::string& fs, const std::string& gs) {
  id_ = gl::CreateProgram();
  GLuint shaders[3] = {Compile(name, GL_VERTEX_SHADER, vs), Compile(name, GL_FRAGMENT_SHADER, fs),
                       gs.empty() ? 0u : Compile(name, GL_GEOMETRY_SHADER, gs)};
  for (GLuint s : shaders)
    if (s) gl::AttachShader(id_, s);
  gl::LinkProgram(id_);
  for (GLuint s : shaders)
    if (s) gl::DeleteShader(s);
  GLint ok = 0;
  gl::GetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl::GetProgramiv(id_, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(static_cast<size_t>(n) + 1, '\0');
    gl::GetProgramInfoLog(id_, n, nullptr, log.data());
    throw std::runtime_error("shader program '" + name + "' does not link: " + log.data());
  }
}

GlProgram::~GlProgram() {
  if (id_) gl::DeleteProgram(id_);
}

GlProgram& GlProgram::operator=(GlProgram&& o) noexcept {
  std::swap(id_, o.id_);
  std::swap(locations_, o.locations_);
  return *this;
}

GLint GlProgram::Location(const char* name) {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint loc = gl::GetUniformLocation(id_, name);
  locations_[name] = loc;
  return loc;
}

void GlProgram::Set(const char* n, int v) { gl::Uniform1i(Location(n), v); }
void GlProgram::Set(const char* n, float v) { gl::Uniform1f(Location(n), v); }
void GlProgram::Set(const char* n, const Eigen::Vector2f& v) { gl::Uniform2f(Location(n), v.x(), v.y()); }
void GlProgram::Set(const char* n, const Eigen::Vector3f& v) { gl::Uniform3f(Location(n), v.x(), v.y(), v.z()); }
void GlProgram::Set(const char* n, const Eigen::Vector4f& v) {
  gl::Uniform4f(Location(n), v.x(), v.y(), v.z(), v.w());
}
void GlProgram::Set(const char* n, const Eigen::Matrix4f& m) {
  gl::UniformMatrix4fv(Location(n), 1, GL_FALSE, m.data());  // Eigen is column-major, as GL expects
}

GlVertexArray::GlVertexArray() {
  gl::GenVertexArrays(1, &vao);
  gl::GenBuffers(1, &vbo);
}

GlVertexArray::~GlVertexArray() {
  if (ebo) gl::DeleteBuffers(1, &ebo);
  gl::DeleteBuffers(1, &vbo);
  gl::DeleteVertexArrays(1, &vao);
}

void GlVertexArray::Upload(const void* data, size_t bytes, GLsizei vertices, bool dynamic) {
  gl::BindBuffer(GL_ARRAY_BUFFER, vbo);
  gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, dynamic ? GL_DYNAMIC_DRAW : GL_STATIC_DRAW);
  count = vertices;
}

void GlVertexArray::Attribute(GLuint index, GLint size, GLenum type, GLsizei stride, size_t offset) {
  gl::BindVertexArray(vao);
  gl::BindBuffer(GL_ARRAY_BUFFER, vbo);
  gl::VertexAttribPointer(index, size, type, type == GL_FLOAT ? GL_FALSE : GL_TRUE, stride,
                          reinterpret_cast<const void*>(offset));
  gl::EnableVertexAttribArray(index);
}

void GlVertexArray::UploadIndices(const std::vector<uint32_t>& idx) {
  gl::BindVertexArray(vao);
  if (!ebo) gl::GenBuffers(1, &ebo);
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);  // recorded in the vertex array
  gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(uint32_t)), idx.data(),
                 GL_STATIC_DRAW);
  indices = static_cast<GLsizei>(idx.size());
}

void GlVertexArray::Draw(GLenum mode) const {
  gl::BindVertexArray(vao);
  if (indices > 0) gl::DrawElements(mode, indices, GL_UNSIGNED_INT, nullptr);
  else if (count > 0) gl::DrawArrays(mode, 0, count);
}

}  // namespace fathom::render
