#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/shaders.h"

namespace fathom::render {

namespace {

std::string Vertex(const char* body) {
  return std::string("#version 330 core\n") + shaders::kWaterGlsl + shaders::kSkyGlsl + body;
}
std::string Fogged(const char* body) { return std::string(shaders::kFogFsHeader) + body; }
std::string WithSky(const char* body) { return std::string(shaders::kFogFsHeader) + shaders::kSkyGlsl + body; }

Eigen::Matrix4f ToF(const Eigen::Matrix4d& m) { return m.cast<float>(); }
Eigen::Vector3f ToF(const Eigen::Vector3d& v) { return v.cast<float>(); }

struct LineVertex {
  float pos[3];
  uint8_t rgba[4];
};

void UploadMesh(const std::vector<MeshVertex>& v, GlVertexArray* va) {
  va->Upload(v.data(), v.size() * sizeof(MeshVertex), static_cast<GLsizei>(v.size()));
  const GLsizei stride = sizeof(MeshVertex);
  va->Attribute(0, 3, GL_FLOAT, stride, offsetof(MeshVertex, pos));
  va->Attribute(1, 3, GL_FLOAT, stride, offsetof(MeshVertex, normal));
  va->Attribute(2, 4, GL_UNSIGNED_BYTE, stride, offsetof(MeshVertex, rgba));
}

constexpr double kPi = 3.14159265358979323846;
constexpr float kDiscRadius = 600.0f;  // m
// The water (docs/rendering.md): fog = kFogPerVisibility / visibility per metre, light
// extinction per metre of depth (red, green, blue), water colour near the surface.
constexpr double kFogPerVisibility = 2.5;
constexpr double kLightK[3] = {0.14, 0.045, 0.03};
constexpr double kWater[3] = {0.10, 0.42, 0.53};

// The seabed's 5 m x 5 m tile: rippled sand (value noise, tileable), a 1 m
// grid and a bolder line at the tile's edge (the 5 m grid). RGB, deterministic.
std::vector<uint8_t> SeabedTexture(int n) {
  const auto hash = [](int x, int y) {
    uint32_t h = static_cast<uint32_t>(x) * 374761393u + static_cast<uint32_t>(y) * 668265263u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return ((h ^ (h >> 16)) & 0xffff) / 65535.0;
  };
  const auto noise = [&](double x, double y, int period) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
    const auto h = [&](int i, int j) { return hash(((i % period) + period) % period, ((j % period) + period) % period); };
    const double a = h(x0, y0) + sx * (h(x0 + 1, y0) - h(x0, y0));
    const double b = h(x0, y0 + 1) + sx * (h(x0 + 1, y0 + 1) - h(x0, y0 + 1));
    return a + sy * (b - a);
  };
  std::vector<uint8_t> img(static_cast<size_t>(n) * n * 4, 255);
  const double sand[3] = {0.74, 0.68, 0.52}, line[3] = {0.28, 0.25, 0.20};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = (i + 0.5) / n, v = (j + 0.5) / n;  // tile coordinates, 0-1 = 5 m
      double s = 0, amp = 0.5;
      for (int o = 0, f = 5; o < 5; ++o, f *= 2, amp *= 0.5) s += amp * noise(u * f, v * f, f);
      const double ripple = 0.5 + 0.5 * std::sin(2 * kPi * (15 * u + 5 * v) + 3.0 * noise(u * 5, v * 5, 5));
      const double value = 0.7 + 0.45 * (0.65 * s + 0.35 * ripple);
      // Distance to the nearest grid line, in metres.
      const double du = std::fabs(u * 5 - std::round(u * 5)), dv = std::fabs(v * 5 - std::round(v * 5));
      const double d1 = std::min(du, dv);
      const double d5 = std::min(std::min(u, 1 - u), std::min(v, 1 - v)) * 5;
      const double px = 5.0 / n;  // metres per texel
      const double w1 = std::clamp(1.0 - (d1 - 0.012) / px, 0.0, 1.0) * 0.45;
      const double w5 = std::clamp(1.0 - (d5 - 0.03) / px, 0.0, 1.0) * 0.8;
      const double w = std::max(w1, w5);
      for (int c = 0; c < 3; ++c)
        img[(static_cast<size_t>(j) * n + i) * 4 + c] =
            static_cast<uint8_t>(std::clamp((sand[c] * value) * (1 - w) + line[c] * w, 0.0, 1.0) * 255.0);
    }
  return img;
}

// A disc around the origin whose rings widen geometrically (each about 1/11
// of its radius beyond the last), so per-vertex fog interpolates finely
// wherever the eye looks: (x, y) vertex pairs in metres and triangle indices.
void Disc(float radius, std::vector<float>* xy, std::vector<uint32_t>* tri) {
  const int rings = 48, segments = 72;
  const double a = 0.4, b = std::log(radius / a + 1.0) / rings;
  xy->assign({0.0f, 0.0f});  // the centre, vertex 0
  for (int i = 1; i <= rings; ++i) {
    const double r = a * (std::exp(b * i) - 1.0);
    for (int k = 0; k < segments; ++k) {
      const double ang = 2 * kPi * k / segments;
      xy->push_back(static_cast<float>(r * std::cos(ang)));
      xy->push_back(static_cast<float>(r * std::sin(ang)));
    }
  }
  const auto at = [&](int ring, int seg) -> uint32_t {  // ring >= 1
    return static_cast<uint32_t>(1 + (ring - 1) * segments + seg % segments);
  };
  for (int k = 0; k < segments; ++k) tri->insert(tri->end(), {0u, at(1, k), at(1, k + 1)});
  for (int i = 1; i < rings; ++i)
    for (int k = 0; k < segments; ++k)
      tri->insert(tri->end(), {at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k), at(i + 1, k + 1), at(i, k + 1)});
}

// Triangles covering normalised device coordinates [-1, 1]^2 in nx x ny cells.
std::vector<float> ScreenGrid(int nx, int ny) {
  std::vector<float> out;
  const auto put = [&](int i, int j) {
    out.push_back(-1.0f + 2.0f * i / nx);
    out.push_back(-1.0f + 2.0f * j / ny);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      put(i, j), put(i + 1, j), put(i + 1, j + 1);
      put(i, j), put(i + 1, j + 1), put(i, j + 1);
    }
  return out;
}

}  // namespace

// A multisampled colour + depth target and, when multisampled, the plain
// target it resolves into (the one read back).
struct Scene::Framebuffer {
  GLuint fbo = 0, color = 0, depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  int samples = 1;
  Framebuffer(int w, int h, int requested) {
    GLint max_samples = 1;
    gl::GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::max(1, std::min(requested, static_cast<int>(max_samples)));
    gl::GenFramebuffers(1, &fbo);
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl::GenRenderbuffers(1, &color);
    gl::BindRenderbuffer(GL_RENDERBUFFER, color);
    if (samples > 1) gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    else gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    gl::GenRenderbuffers(1, &depth);
    gl::BindRenderbuffer(GL_RENDERBUFFER, depth);
    if (samples > 1) gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    else gl::RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("the OpenGL framebuffer of " + std::to_string(w) + "x" + std::to_string(h) +
                               " px is incomplete");
    if (samples > 1) {
      gl::GenFramebuffers(1, &resolve_fbo);
      gl::BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
      gl::GenRenderbuffers(1, &resolve_color);
      gl::BindRenderbuffer(GL_RENDERBUFFER, resolve_color);
      gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
      if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("the OpenGL resolve framebuffer is incomplete");
    }
    gl::Check("creating the framebuffer");
  }
  ~Framebuffer() {
    GLuint fbos[2] = {fbo, resolve_fbo}, rbs[3] = {color, depth, resolve_color};
    gl::DeleteFramebuffers(2, fbos);
    gl::DeleteRenderbuffers(3, rbs);
  }
};

Scene::Scene(const SceneSettings& settings, std::vector<TriangleMesh> vehicles, int width, int height,
             TextOverlay* overlay)
    : settings_(settings), width_(width), height_(height), overlay_(overlay), meshes_(std::move(vehicles)) {
  fb_ = std::make_unique<Framebuffer>(width, height, settings.samples);
  samples_ = fb_->samples;
  mesh_prog_ = GlProgram("mesh", Vertex(shaders::kMeshVs), Fogged(shaders::kMeshFs));
  seabed_prog_ = GlProgram("seabed", Vertex(shaders::kSeabedVs), Fogged(shaders::kSeabedFs));
  surface_prog_ = GlProgram("surface", Vertex(shaders::kSurfaceVs), Fogged(shaders::kSurfaceFs));
  surface_above_prog_ = GlProgram("surface_above", Vertex(shaders::kSurfaceVs), WithSky(shaders::kSurfaceAboveFs));
  background_prog_ = GlProgram("background", Vertex(shaders::kBackgroundVs), shaders::kColorFs);
  line_prog_ = GlProgram("line", Vertex(shaders::kLineVs), Fogged(shaders::kLineFs), shaders::kLineGs);
  for (const TriangleMesh& m : meshes_) {
    opaque_.push_back(std::make_unique<GlVertexArray>());
    UploadMesh(m.opaque, opaque_.back().get());
    transparent_.push_back(std::make_unique<GlVertexArray>());
    UploadMesh(m.transparent, transparent_.back().get());
  }
  std::vector<float> disc;
  std::vector<uint32_t> disc_triangles;
  Disc(kDiscRadius, &disc, &disc_triangles);
  plane_.Upload(disc.data(), disc.size() * sizeof(float), static_cast<GLsizei>(disc.size() / 2));
  plane_.Attribute(0, 2, GL_FLOAT, 2 * sizeof(float), 0);
  plane_.UploadIndices(disc_triangles);
  const std::vector<float> grid = ScreenGrid(16, 9);
  background_.Upload(grid.data(), grid.size() * sizeof(float), static_cast<GLsizei>(grid.size() / 2));
  background_.Attribute(0, 2, GL_FLOAT, 2 * sizeof(float), 0);
  std::vector<MeshVertex> ball;
  AppendSphere(1.0, Eigen::Isometry3d::Identity(), SceneColors::Reference().cast<double>(), 16, 10, &ball);
  UploadMesh(ball, &marker_);
  lines_.Upload(nullptr, 0, 0, true);
  lines_.Attribute(0, 3, GL_FLOAT, sizeof(LineVertex), offsetof(LineVertex, pos));
  lines_.Attribute(1, 4, GL_UNSIGNED_BYTE, sizeof(LineVertex), offsetof(LineVertex, rgba));

  const int n = 512;
  const std::vector<uint8_t> sand = SeabedTexture(n);
  gl::GenTextures(1, &sand_);
  gl::BindTexture(GL_TEXTURE_2D, sand_);
  gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, sand.data());
  gl::GenerateMipmap(GL_TEXTURE_2D);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  gl::Check("building the scene");
}

Scene::~Scene() {
  if (sand_) gl::DeleteTextures(1, &sand_);
}

void Scene::SetWater(GlProgram& p, const Camera& cam, double t) {
  p.Use();
  p.Set("u_viewproj", ToF(Eigen::Matrix4d(cam.proj * cam.view)));
  p.Set("u_eye", ToF(cam.eye));
  // Distance fog for the perspective cameras; the plan view looks down through
  // the water column instead.
  p.Set("u_fog", cam.orthographic ? 0.0f : static_cast<float>(kFogPerVisibility / settings_.visibility));
  p.Set("u_column", cam.orthographic ? static_cast<float>(0.6 / settings_.visibility) : 0.0f);
  const Eigen::Array3d k_light(kLightK[0], kLightK[1], kLightK[2]), water(kWater[0], kWater[1], kWater[2]);
  p.Set("u_k_light", Eigen::Vector3f(k_light.cast<float>()));
  p.Set("u_water", Eigen::Vector3f(water.cast<float>()));
  const Eigen::Array3d water_eye = water * (-k_light * std::max(0.0, cam.eye.z())).exp();
  p.Set("u_water_eye", Eigen::Vector3f(water_eye.cast<float>()));
  p.Set("u_time", static_cast<float>(std::fmod(t, 10000.0)));
}

void Scene::Draw(const Camera& cam, const FrameContent& frame) {
  gl::BindFramebuffer(GL_FRAMEBUFFER, fb_->fbo);
  gl::Viewport(0, 0, width_, height_);
  // Every pixel gets drawn (the background fills whatever nothing else covers): clear depth only.
  gl::Clear(GL_DEPTH_BUFFER_BIT);
  gl::Disable(GL_CULL_FACE);
  gl::Disable(GL_BLEND);
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LEQUAL);
  gl::DepthMask(GL_TRUE);

  // Opaque vehicles first: the depth test then skips the seabed behind them.
  DrawVehicles(cam, frame, false);

  // Seabed and, for the perspective cameras, the surface: discs under and above the eye.
  const float scale = cam.orthographic ? std::max(1.0f, static_cast<float>(1.0 / cam.proj(1, 1)) * 4.0f / kDiscRadius) : 1.0f;
  SetWater(seabed_prog_, cam, frame.t);
  seabed_prog_.Set("u_center", Eigen::Vector3f(static_cast<float>(cam.eye.x()), static_cast<float>(cam.eye.y()),
                                               static_cast<float>(settings_.seabed)));
  seabed_prog_.Set("u_scale", scale);
  seabed_prog_.Set("u_sand", 0);
  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindTexture(GL_TEXTURE_2D, sand_);
  plane_.Draw(GL_TRIANGLES);
  const bool above = !cam.orthographic && cam.eye.z() < 0.0;  // a camera in the air: the surface comes last
  if (!cam.orthographic && !above) {
    SetWater(surface_prog_, cam, frame.t);
    surface_prog_.Set("u_center",
                      Eigen::Vector3f(static_cast<float>(cam.eye.x()), static_cast<float>(cam.eye.y()), 0.0f));
    plane_.Draw(GL_TRIANGLES);
  }

  // The water itself wherever nothing opaque is (depth still at the far plane).
  gl::DepthMask(GL_FALSE);
  SetWater(background_prog_, cam, frame.t);
  background_prog_.Set("u_inv_viewproj", ToF(Eigen::Matrix4d((cam.proj * cam.view).inverse())));
  background_.Draw(GL_TRIANGLES);
  gl::DepthMask(GL_TRUE);

  DrawLines(cam, frame);
  DrawVehicles(cam, frame, true);
  if (above) {
    // The surface seen from the air, translucent over whatever is below it.
    gl::Enable(GL_BLEND);
    gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl::DepthMask(GL_FALSE);
    SetWater(surface_above_prog_, cam, frame.t);
    surface_above_prog_.Set("u_center",
                            Eigen::Vector3f(static_cast<float>(cam.eye.x()), static_cast<float>(cam.eye.y()), 0.0f));
    plane_.Draw(GL_TRIANGLES);
    gl::DepthMask(GL_TRUE);
    gl::Disable(GL_BLEND);
  }
  if (overlay_) overlay_->Draw(frame.overlay, width_, height_);
  gl::Check("drawing the frame");
}

void Scene::DrawVehicles(const Camera& cam, const FrameContent& frame, bool transparent) {
  SetWater(mesh_prog_, cam, frame.t);
  if (transparent) {
    gl::Enable(GL_BLEND);
    gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl::DepthMask(GL_FALSE);
  }
  mesh_prog_.Set("u_emissive", 0.0f);
  const size_t n = std::min(frame.vehicles.size(), meshes_.size());
  for (size_t i = 0; i < n; ++i) {
    const GlVertexArray& va = transparent ? *transparent_[i] : *opaque_[i];
    if (va.count == 0) continue;
    mesh_prog_.Set("u_model", ToF(frame.vehicles[i].matrix()));
    gl::BindVertexArray(va.vao);
    gl::DrawArrays(GL_TRIANGLES, 0, va.count);
  }
  if (!transparent) {
    // Reference points: small glowing balls, sized to be seen next to the vehicle.
    mesh_prog_.Set("u_emissive", 0.55f);
    gl::BindVertexArray(marker_.vao);
    for (size_t i = 0; i < frame.references.size(); ++i) {
      double r = 0.12;
      if (i < meshes_.size()) r = std::max(0.06, 0.18 * meshes_[i].radius);
      if (cam.orthographic) r *= 2.5;
      Eigen::Affine3d T = Eigen::Translation3d(frame.references[i]) * Eigen::Scaling(r);
      mesh_prog_.Set("u_model", ToF(T.matrix()));
      gl::DrawArrays(GL_TRIANGLES, 0, marker_.count);
    }
  }
  gl::DepthMask(GL_TRUE);
  gl::Disable(GL_BLEND);
}

void Scene::DrawLines(const Camera& cam, const FrameContent& frame) {
  std::vector<LineVertex> path, trail;
  const auto put = [](std::vector<LineVertex>* out, const Eigen::Vector3d& p, const Eigen::Vector4f& c) {
    LineVertex v;
    for (int k = 0; k < 3; ++k) v.pos[k] = static_cast<float>(p[k]);
    for (int k = 0; k < 4; ++k) v.rgba[k] = static_cast<uint8_t>(std::lround(255.0f * std::clamp(c[k], 0.0f, 1.0f)));
    out->push_back(v);
  };
  for (const auto& poly : frame.paths)
    for (size_t k = 0; k + 1 < poly.size(); ++k) {
      put(&path, poly[k], SceneColors::Path());
      put(&path, poly[k + 1], SceneColors::Path());
    }
  for (const auto& poly : frame.trails) {
    // Older trail fades out.
    const double n = static_cast<double>(poly.size());
    for (size_t k = 0; k + 1 < poly.size(); ++k) {
      Eigen::Vector4f c0 = SceneColors::Trail(), c1 = c0;
      c0[3] *= static_cast<float>(0.25 + 0.75 * k / n);
      c1[3] *= static_cast<float>(0.25 + 0.75 * (k + 1) / n);
      put(&trail, poly[k], c0);
      put(&trail, poly[k + 1], c1);
    }
  }
  if (path.empty() && trail.empty()) return;
  SetWater(line_prog_, cam, frame.t);
  line_prog_.Set("u_viewport", Eigen::Vector2f(static_cast<float>(width_), static_cast<float>(height_)));
  gl::Enable(GL_BLEND);
  gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl::DepthMask(GL_FALSE);
  gl::BindVertexArray(lines_.vao);
  const float scale = static_cast<float>(height_) / 720.0f;
  for (const auto* list : {&path, &trail}) {
    if (list->empty()) continue;
    lines_.Upload(list->data(), list->size() * sizeof(LineVertex), static_cast<GLsizei>(list->size()), true);
    line_prog_.Set("u_width", std::max(2.0f, (list == &path ? 3.0f : 2.5f) * scale));
    gl::DrawArrays(GL_LINES, 0, lines_.count);
  }
  gl::DepthMask(GL_TRUE);
  gl::Disable(GL_BLEND);
}

void Scene::ReadPixels(uint8_t* rgba) {
  if (fb_->samples > 1) {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fb_->fbo);
    gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, fb_->resolve_fbo);
    gl::BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fb_->resolve_fbo);
  } else {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fb_->fbo);
  }
  gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  gl::Check("reading the frame back");
}

}  // namespace fathom::render
