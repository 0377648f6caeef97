// GLSL 3.30 core sources of the scene. World space is NED (render/camera.h):
// "up" is -z and depth below the surface is +z.
//
// The underwater look, shared by every program (kWaterGlsl):
//   light at depth z:    L(z) = exp(-k_light * z), per channel (red fades first)
//   water colour:        c_w(dir) = water * L(z_eye) * (0.55 + 0.6 smoothstep(-0.6, 1, up))
//   seen through water:  c = c_obj * T + c_w(dir) * (1 - T),  T = exp(-fog * d * (1.6, 1.0, 0.85))
//                        (d: eye-to-point distance; fog = 3 / visibility)
//   plan view (ortho):   no distance fog; T = exp(-column * z) for the water column above.
//   eye above the water (a camera over a surface vehicle): the air is clear, so
//                        d is only the part of the eye-to-point ray below the
//                        surface, d = |p - eye| z_p / (z_p - z_eye) for z_p > 0, 0
//                        above it; the sky (kSkyGlsl) is the background of rays
//                        going up, and the surface is drawn last, translucent
//                        (kSurfaceAboveFs), over what lies under it: the
//                        waterline shows on a hull.
// T and the added water colour are computed per vertex (llvmpipe shades every
// pixel on the CPU: per-pixel exp() over a 1280x720 frame costs more than the
// rest of the frame); the seabed and surface are meshed finely near the eye for that.
#ifndef FATHOM_RENDER_SHADERS_H_
#define FATHOM_RENDER_SHADERS_H_

namespace fathom::render::shaders {

inline const char* kWaterGlsl = R"(
uniform vec3 u_eye;
uniform float u_fog;
uniform float u_column;
uniform vec3 u_k_light;
uniform vec3 u_water;
uniform vec3 u_water_eye;  // u_water * LightAt(eye depth)
uniform float u_time;

vec3 LightAt(float depth) { return exp(-u_k_light * max(depth, 0.0)); }

vec3 WaterColor(vec3 dir) { return u_water_eye * (0.55 + 0.6 * smoothstep(-0.6, 1.0, -dir.z)); }

// Seen through the water from the eye: c = c_obj * transmit + add.
void Water(vec3 pos, out vec3 transmit, out vec3 add) {
  vec3 d = pos - u_eye;
  float dist = length(d);
  if (u_eye.z < 0.0) dist = pos.z > 0.0 ? dist * pos.z / max(pos.z - u_eye.z, 1e-6) : 0.0;  // wet part only
  transmit = exp(-(u_fog * dist + u_column * max(pos.z, 0.0)) * vec3(1.6, 1.0, 0.85));
  vec3 water = u_fog > 0.0 ? WaterColor(d / max(dist, 1e-6)) : u_water * LightAt(pos.z) * 0.8;
  add = water * (1.0 - transmit);
}
)";

// The sky seen from above the water: pale at the horizon, blue overhead.
inline const char* kSkyGlsl = R"(
vec3 SkyColor(vec3 dir) {
  float up = clamp(-dir.z, 0.0, 1.0);
  return mix(vec3(0.86, 0.91, 0.96), vec3(0.36, 0.56, 0.84), pow(up, 0.6));
}
)";

// The fragment stage of everything fogged per vertex.
inline const char* kFogFsHeader = R"(#version 330 core
in vec3 v_transmit;
in vec3 v_add;
out vec4 o_color;
vec3 Fog(vec3 c) { return c * v_transmit + v_add; }
)";

// Vehicles and markers: position, normal, colour; one model matrix per draw.
// Lit per pixel, fogged per vertex (a vehicle is small next to the visibility).
inline const char* kMeshVs = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_model;
uniform mat4 u_viewproj;
out vec3 v_pos;
out vec3 v_normal;
out vec4 v_color;
out vec3 v_transmit;
out vec3 v_add;
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  v_pos = p.xyz;
  v_normal = mat3(u_model) * a_normal;
  v_color = a_color;
  Water(p.xyz, v_transmit, v_add);
  gl_Position = u_viewproj * p;
}
)";

inline const char* kMeshFs = R"(
in vec3 v_pos;
in vec3 v_normal;
in vec4 v_color;
uniform vec3 u_eye;
uniform vec3 u_k_light;
uniform float u_emissive;
// Sunlight through the surface, from above and a little from the north-east.
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_pos);
  if (dot(n, v) < 0.0) n = -n;  // two-sided: URDF meshes come with any winding
  const vec3 l = vec3(0.313, 0.224, -0.894);
  float diffuse = max(dot(n, l), 0.0);
  float sky = 0.5 - 0.5 * n.z;  // hemisphere ambient: brighter facing up
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 24.0) * 0.3;
  vec3 lit = (v_color.rgb * (0.30 + 0.35 * sky + 0.7 * diffuse) + vec3(spec)) * exp(-u_k_light * max(v_pos.z, 0.0));
  o_color = vec4(Fog(mix(lit, v_color.rgb, u_emissive)), v_color.a);
}
)";

// Seabed and surface: a disc of rings spaced ever wider away from the eye
// (render/scene.cc), centred under it at depth u_depth; fogged per vertex.
inline const char* kSeabedVs = R"(
layout(location = 0) in vec2 a_xy;
uniform mat4 u_viewproj;
uniform vec3 u_center;
uniform float u_scale;
out vec2 v_uv;
out vec3 v_transmit;
out vec3 v_add;
void main() {
  vec3 p = vec3(u_center.xy + a_xy * u_scale, u_center.z);
  v_uv = p.xy / 5.0;  // the texture tile is 5 m
  Water(p, v_transmit, v_add);
  v_transmit *= LightAt(p.z) * 1.1;  // the light reaching the seabed, folded into what reaches the eye
  gl_Position = u_viewproj * vec4(p, 1.0);
}
)";

// Sand with a 1 m grid and a bolder 5 m one baked in (mipmapped: lines fade with distance, no aliasing).
inline const char* kSeabedFs = R"(
in vec2 v_uv;
uniform sampler2D u_sand;
void main() { o_color = vec4(Fog(texture(u_sand, v_uv).rgb), 1.0); }
)";

// The surface from below: Snell's window (the sky, within 48.6 degrees of the
// vertical), total internal reflection of the water outside it, gentle moving
// ripples on the window's edge. Fogged per vertex, the window per pixel.
inline const char* kSurfaceVs = R"(
layout(location = 0) in vec2 a_xy;
uniform mat4 u_viewproj;
uniform vec3 u_center;
out vec3 v_pos;
out vec3 v_transmit;
out vec3 v_add;
void main() {
  v_pos = vec3(u_center.xy + a_xy, 0.0);
  Water(v_pos, v_transmit, v_add);
  gl_Position = u_viewproj * vec4(v_pos, 1.0);
}
)";

inline const char* kSurfaceFs = R"(
in vec3 v_pos;
uniform vec3 u_eye;
uniform vec3 u_water;
uniform float u_time;
void main() {
  vec3 dir = normalize(v_pos - u_eye);
  float ripple = 0.025 * (sin(v_pos.x * 2.1 + u_time * 1.3) + sin(v_pos.y * 1.7 - u_time * 1.1));
  float up = clamp(-dir.z + ripple, 0.0, 1.0);
  float window = smoothstep(0.63, 0.69, up);
  vec3 sky = vec3(0.80, 0.93, 1.00) * (0.85 + 0.15 * up);
  o_color = vec4(Fog(mix(u_water * 0.8, sky, window)), 1.0);
}
)";

// The surface from above: the water's colour, the sky reflected by Fresnel's
// law (Schlick, n = 1.33) on gentle moving ripples, and a haze towards the
// horizon. Translucent (alpha = what is reflected, at least 0.55), so a hull
// under the surface shows through it, tinted, and its waterline is visible.
inline const char* kSurfaceAboveFs = R"(
in vec3 v_pos;
uniform vec3 u_eye;
uniform vec3 u_water;
uniform float u_time;
void main() {
  vec3 d = v_pos - u_eye;
  float dist = length(d);
  vec3 dir = d / max(dist, 1e-6);
  float a = 0.05 / (1.0 + dist / 6.0);  // ripples fade with distance (no moire at the horizon)
  vec3 n = normalize(vec3(a * sin(v_pos.x * 2.3 + u_time * 1.4), a * sin(v_pos.y * 1.9 - u_time * 1.2), -1.0));
  float c = clamp(-dot(dir, n), 0.0, 1.0);
  float fresnel = 0.02 + 0.98 * pow(1.0 - c, 5.0);
  vec3 refl = SkyColor(reflect(dir, n));
  vec3 deep = u_water * 0.55;
  vec3 col = mix(deep, refl, fresnel);
  float haze = 1.0 - exp(-dist / 250.0);
  col = mix(col, SkyColor(vec3(dir.xy, -0.02)), haze);
  o_color = vec4(col, max(0.55, fresnel) + (1.0 - max(0.55, fresnel)) * haze);
}
)";

inline const char* kColorFs = R"(#version 330 core
in vec3 v_color;
out vec4 o_color;
void main() { o_color = vec4(v_color, 1.0); }
)";

// Background: the water itself per view ray, on a coarse screen grid at the
// far plane, drawn last so it shades only what nothing else covers.
inline const char* kBackgroundVs = R"(
layout(location = 0) in vec2 a_ndc;
uniform mat4 u_inv_viewproj;
out vec3 v_color;
void main() {
  vec4 a = u_inv_viewproj * vec4(a_ndc, -1.0, 1.0);
  vec4 b = u_inv_viewproj * vec4(a_ndc, 1.0, 1.0);
  vec3 dir = normalize(b.xyz / b.w - a.xyz / a.w);
  v_color = u_fog > 0.0 ? WaterColor(dir) : u_water * 0.5;
  if (u_eye.z < 0.0) v_color = dir.z < 0.0 ? SkyColor(dir) : u_water * 0.55;  // above the water
  gl_Position = vec4(a_ndc, 1.0, 1.0);
}
)";

// Polylines (mission path, trail) as screen-space ribbons u_width pixels wide.
inline const char* kLineVs = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_viewproj;
out vec4 g_color;
out vec3 g_transmit;
out vec3 g_add;
void main() {
  g_color = vec4(a_color.rgb * mix(LightAt(a_pos.z), vec3(1.0), 0.6), a_color.a);
  Water(a_pos, g_transmit, g_add);
  gl_Position = u_viewproj * vec4(a_pos, 1.0);
}
)";

inline const char* kLineGs = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in vec4 g_color[];
in vec3 g_transmit[];
in vec3 g_add[];
uniform vec2 u_viewport;
uniform float u_width;
out vec4 v_color;
out vec3 v_transmit;
out vec3 v_add;
out float v_across;
void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  if (a.w <= 1e-4 || b.w <= 1e-4) return;  // behind the eye: dropped (segments are short)
  vec2 sa = a.xy / a.w * u_viewport, sb = b.xy / b.w * u_viewport;
  vec2 d = sb - sa;
  if (dot(d, d) < 1e-8) d = vec2(1.0, 0.0);
  vec2 n = normalize(vec2(-d.y, d.x)) * (u_width * 0.5 + 1.0);
  vec2 na = n * 2.0 / u_viewport * a.w, nb = n * 2.0 / u_viewport * b.w;
  v_color = g_color[0]; v_transmit = g_transmit[0]; v_add = g_add[0];
  v_across = -1.0; gl_Position = vec4(a.xy - na, a.zw); EmitVertex();
  v_across = 1.0;  gl_Position = vec4(a.xy + na, a.zw); EmitVertex();
  v_color = g_color[1]; v_transmit = g_transmit[1]; v_add = g_add[1];
  v_across = -1.0; gl_Position = vec4(b.xy - nb, b.zw); EmitVertex();
  v_across = 1.0;  gl_Position = vec4(b.xy + nb, b.zw); EmitVertex();
  EndPrimitive();
}
)";

inline const char* kLineFs = R"(
in vec4 v_color;
in float v_across;
uniform float u_width;
void main() {
  float px = abs(v_across) * (u_width * 0.5 + 1.0);
  float alpha = clamp(u_width * 0.5 + 0.5 - px, 0.0, 1.0);  // one-pixel soft edge
  o_color = vec4(Fog(v_color.rgb), v_color.a * alpha);
}
)";

// Overlay: screen-space quads (pixels, top-left origin), text from a one-channel atlas.
inline const char* kOverlayVs = R"(#version 330 core
layout(location = 0) in vec2 a_px;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_viewport;
out vec2 v_uv;
out vec4 v_color;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = vec4(a_px.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_px.y / u_viewport.y * 2.0, 0.0, 1.0);
}
)";

inline const char* kOverlayFs = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 o_color;
void main() {
  float coverage = v_uv.x < 0.0 ? 1.0 : texture(u_atlas, v_uv).r;  // uv < 0: a solid panel
  o_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

}  // namespace fathom::render::shaders

#endif  // FATHOM_RENDER_SHADERS_H_
