#include "bench/wedge_pass.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "pipeline/scene/bunny_plane.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/scene.hpp"
#include "pipeline/techniques/wedge02/penumbra_wedges.hpp"
#include "pipeline/techniques/wedge02/wedge_constants.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/wedge02/penumbra_wedge.hpp"
#include "tests/support/osmesa_peer.hpp"

namespace bench {

namespace {

constexpr int kWedgeSize = 512;
constexpr float kFullLight = 255.0f;  // wedge02's default k

// The default scene's prepass geometry and wedges, in clip space, with the
// wedge program's constants, as wedge02 builds them with its defaults.
struct WedgeScene {
  std::vector<glm::vec4> prepass_clip;
  std::vector<uint32_t> prepass_indices;
  std::vector<shaders::WedgeConstants> constants;
  std::vector<std::vector<glm::vec4>> wedge_clip;
  std::vector<std::vector<uint32_t>> wedge_indices;
  shaders::WedgeProgramSettings settings;
  int eye_inside = 0;  // wedges holding the eye (drawn differently; none here)
};

void addPrepass(WedgeScene& w, const pipeline::Scene& scene, const pipeline::Mat4& vp) {
  for (const pipeline::SceneObject& o : scene.objects) {
    const auto base = static_cast<uint32_t>(w.prepass_clip.size());
    for (const glm::vec3& p : o.mesh.positions)
      w.prepass_clip.push_back(pipeline::transformToClip(vp, p));
    for (const auto& t : o.mesh.triangles)
      for (uint32_t i : t)
        w.prepass_indices.push_back(base + i);
  }
}

void addWedges(WedgeScene& w, const pipeline::Scene& scene, const pipeline::Mat4& vp) {
  const pipeline::Light& light = scene.lights.at(0);
  const pipeline::WedgeBounds bounds = pipeline::wedgeBounds(scene, light.center);
  const double eps = 1e-9 * glm::length(bounds.hi - bounds.lo);
  for (const pipeline::SceneObject& o : scene.objects) {
    if (!o.casts) continue;
    const pipeline::EdgeAdjacency adjacency = pipeline::buildEdgeAdjacency(o.mesh);
    for (const pipeline::PenumbraWedge& wedge : pipeline::buildPenumbraWedges(
             o.mesh, adjacency, light.center, pipeline::sphereRadius(light), bounds,
             pipeline::WedgeOptions{}, nullptr)) {
      shaders::WedgeConstants& k = w.constants.emplace_back(pipeline::wedgeConstants<float>(wedge));
      k.eye_inside = pipeline::insideWedge(wedge, scene.camera.eye, eps);
      w.eye_inside += k.eye_inside ? 1 : 0;
      std::vector<glm::vec4>& clip = w.wedge_clip.emplace_back();
      std::vector<uint32_t>& indices = w.wedge_indices.emplace_back();
      for (const glm::dvec3& p : wedge.triangles) {
        indices.push_back(static_cast<uint32_t>(clip.size()));
        clip.push_back(pipeline::transformToClip(vp, glm::vec3(p)));
      }
    }
  }
}

const WedgeScene& wedgeScene() {
  static const WedgeScene w = [] {
    WedgeScene s;
    const pipeline::Scene scene = pipeline::loadScene(pipeline::sceneDirectory() + "/default.json");
    const pipeline::Mat4 vp = pipeline::viewProjection(scene.camera, kWedgeSize, kWedgeSize);
    addPrepass(s, scene, vp);
    addWedges(s, scene, vp);
    const pipeline::Mat4 inv = pipeline::inverse(vp);
    for (int i = 0; i < 16; ++i)
      s.settings.inverse_vp[i] = static_cast<float>(inv[i]);
    s.settings.eye = glm::vec3(scene.camera.eye);
    s.settings.width = s.settings.height = kWedgeSize;
    s.settings.k = kFullLight;
    s.settings.relative = false;  // umbra=wedges, the default
    return s;
  }();
  return w;
}

raster::PipelineState wedgeState() {
  raster::PipelineState s =
      pipeline::additiveFacesPass(raster::CompareFunc::Less, raster::CullMode::Back);
  s.depth_stencil.hierarchical_depth = true;  // zmax_culling, the default
  return s;
}

// penumbra's pass, its prepass and depth copy, on one device.
struct PenumbraWedgeFrame {
  raster::Device device;
  raster::DepthStencilSurface ds{kWedgeSize, kWedgeSize, raster::DepthFormat::D24_UNORM_S8_UINT};
  raster::ColorSurface depth_copy{kWedgeSize, kWedgeSize, raster::ColorFormat::R32F};
  raster::ColorSurface li{kWedgeSize, kWedgeSize, raster::ColorFormat::R16_SINT};
  raster::Texture depth;
  std::vector<shaders::PenumbraWedgeProgram<true>> programs;

  explicit PenumbraWedgeFrame(int threads, bool counters = false)
      : device({.threads = threads, .counters = counters}) {
    const WedgeScene& w = wedgeScene();
    ds.clear(1.0f, 0);
    raster::Framebuffer prepass;
    prepass.depth_stencil = &ds;
    device.draw(prepass, pipeline::depthPrepassState(false),
                std::span<const glm::vec4>(w.prepass_clip),
                std::span<const uint32_t>(w.prepass_indices), shaders::ClipPositionVertex{},
                raster::NullFragment{});
    const raster::Texture source = raster::Texture::depth2D(ds);
    shaders::CopyTexel copy;
    copy.source = &source;
    raster::Framebuffer to_copy;
    to_copy.color[0] = &depth_copy;
    device.draw(to_copy, raster::PipelineState{},
                std::span<const glm::vec4>(shaders::fullScreenQuad()),
                shaders::ClipPositionVertex{}, copy);
    depth = raster::Texture::tex2D(depth_copy);
    for (const shaders::WedgeConstants& k : w.constants) {
      shaders::PenumbraWedgeProgram<true>& fs = programs.emplace_back();
      fs.wedge = &k;
      fs.settings = &w.settings;
      fs.depth = &depth;
    }
  }

  raster::DrawCounters run() {
    const WedgeScene& w = wedgeScene();
    const raster::PipelineState s = wedgeState();
    raster::Framebuffer fb;
    fb.color[0] = &li;
    fb.depth_stencil = &ds;
    li.clearInteger(static_cast<int64_t>(kFullLight));
    raster::BatchScope batch(device);
    for (size_t i = 0; i < programs.size(); ++i) {
      device.draw(fb, s, std::span<const glm::vec4>(w.wedge_clip[i]),
                  std::span<const uint32_t>(w.wedge_indices[i]), shaders::ClipPositionVertex{},
                  programs[i]);
    }
    return batch.submit();
  }

  // LI less its clear, pixel after pixel.
  std::vector<int> differences() const {
    std::vector<int> d;
    for (int y = 0; y < kWedgeSize; ++y) {
      for (int x = 0; x < kWedgeSize; ++x) {
        int16_t v = 0;
        std::memcpy(&v, li.row(y) + 2 * x, 2);
        d.push_back(v - static_cast<int>(kFullLight));
      }
    }
    return d;
  }
};

// The wedge program in GLSL 1.20: penumbra_wedge.hpp's wedgeValue with
// wedge02's defaults (linear falloff, shared sides skipped, eq. 3 over one
// denominator, LI from the wedges alone), operation for operation.
constexpr const char* kWedgeGlsl = R"(#version 120
uniform mat4 inv_vp;
uniform vec4 eye;
uniform vec4 size;
uniform float k;
uniform sampler2D depth_tex;
uniform vec4 plane0, plane1, plane2, plane3;  // front, back, left, right: (n, d)
uniform vec4 inv_sides;  // 1 / cosines: front, back along left_dir; front, back along right_dir
uniform vec4 edge;       // 1 / cosines of left, right along edge_dir; left, right shared
vec3 unproject(float nx, float ny, float nz) {
  vec4 c = inv_vp * vec4(nx, ny, nz, 1.0);
  return c.xyz / c.w;
}
float dist(vec4 q, vec3 p) { return q.x * p.x + q.y * p.y + q.z * p.z + q.w; }
vec4 planeOf(int i) { return i == 0 ? plane0 : (i == 1 ? plane1 : (i == 2 ? plane2 : plane3)); }
float intensity(vec3 p) {
  float tlf = abs(dist(plane0, p) * inv_sides.x), tlb = abs(dist(plane1, p) * inv_sides.y);
  float trf = abs(dist(plane0, p) * inv_sides.z), trb = abs(dist(plane1, p) * inv_sides.w);
  float tl = abs(dist(plane2, p) * edge.x), tr = abs(dist(plane3, p) * edge.y);
  float left = tlf + tlb, right = trf + trb;
  float den = (tr + tl) * left * right;
  if (den >= 1.17549435e-38 && den <= 3.40282347e38)
    return clamp((tr * tlb * right + tl * trb * left) / den, 0.0, 1.0);
  float sl = left > 0.0 ? tlb / left : 0.5;
  float sr = right > 0.0 ? trb / right : 0.5;
  float s = tl + tr > 0.0 ? (tr * sl + tl * sr) / (tr + tl) : 0.5 * (sl + sr);
  return clamp(s, 0.0, 1.0);
}
float sOnPlane(int plane, vec3 q) {
  if (plane == 0) return 1.0;
  if (plane == 1) return 0.0;
  if ((plane == 2 ? edge.z : edge.w) > 0.5) return 0.0;
  return intensity(q);
}
void main() {
  float nx = gl_FragCoord.x / size.x * 2.0 - 1.0;
  float ny = 1.0 - gl_FragCoord.y / size.y * 2.0;
  vec3 o = eye.xyz;
  vec3 dir = unproject(nx, ny, 1.0) - o;
  float d = texture2D(depth_tex, gl_FragCoord.xy / size.xy).r;
  vec3 p = unproject(nx, ny, 2.0 * d - 1.0);
  float t_in = 0.0, t_out = 3.0e38;
  int plane_in = -1, plane_out = -1;
  bool outside = false;
  for (int i = 0; i < 4; ++i) {
    vec4 q = planeOf(i);
    float denom = q.x * dir.x + q.y * dir.y + q.z * dir.z;
    float num = dist(q, o);
    if (denom < 0.0) {
      float t = -num / denom;
      if (t > t_in || plane_in < 0) { t_in = t; plane_in = i; }
    } else if (denom > 0.0) {
      float t = -num / denom;
      if (t < t_out) { t_out = t; plane_out = i; }
    } else if (num > 0.0) {
      outside = true;
    }
  }
  vec3 op = p - o;
  float t_p = (op.x * dir.x + op.y * dir.y + op.z * dir.z) /
              (dir.x * dir.x + dir.y * dir.y + dir.z * dir.z);
  float value = 0.0;
  if (!outside && plane_in >= 0 && t_in < t_out && t_in < t_p && t_out > 0.0) {
    float s_f = sOnPlane(plane_in, o + t_in * dir);
    bool p_inside = t_p < t_out || plane_out < 0;
    float s_i = p_inside ? intensity(p) : sOnPlane(plane_out, o + t_out * dir);
    value = k * (s_i - s_f);
  }
  gl_FragColor = vec4(value, 0.0, 0.0, 0.0);
}
)";

// The receivers' window depth as an RGBA32F texture (d, 0, 0, 1).
void uploadDepth(peer::OsMesaPeer& gl) {
  const std::vector<uint32_t> d24 = gl.readDepth24();
  std::vector<float> texels;
  texels.reserve(d24.size() * 4);
  for (uint32_t v : d24)
    texels.insert(texels.end(), {static_cast<float>(v) / 16777215.0f, 0.0f, 0.0f, 1.0f});
  gl.useTexture(kWedgeSize, kWedgeSize, std::span<const float>(texels), false);
}

struct WedgeUniforms {
  int planes[4], inv_sides, edge;
};

void setWedgeUniforms(peer::OsMesaPeer& gl, const WedgeUniforms& at,
                      const shaders::WedgeConstants& k) {
  for (int i = 0; i < 4; ++i)
    gl.setUniform(at.planes[i], k.planes[i]);
  gl.setUniform(at.inv_sides,
                {k.inv_front_left, k.inv_back_left, k.inv_front_right, k.inv_back_right});
  gl.setUniform(at.edge, {k.inv_left_edge, k.inv_right_edge, k.left_shared ? 1.0f : 0.0f,
                          k.right_shared ? 1.0f : 0.0f});
}

// Pixels where llvmpipe's sum differs from penumbra's rounded sum by more
// than the roundings of the integer buffer allow (half a unit per wedge a
// pixel meets, at most 4 here), against the pixels either side changed.
struct Agreement {
  int64_t changed = 0, off = 0;
};
Agreement compareWithPenumbra(const std::vector<float>& llvmpipe_li) {
  PenumbraWedgeFrame ours(1);
  ours.run();
  const std::vector<int> d = ours.differences();
  Agreement a;
  for (size_t i = 0; i < d.size(); ++i) {
    const float theirs = llvmpipe_li[i];
    if (d[i] == 0 && theirs == 0.0f) continue;
    ++a.changed;
    if (!(std::fabs(theirs - static_cast<float>(d[i])) <= 4.0f)) ++a.off;
  }
  return a;
}

}  // namespace

void penumbraWedgePass(benchmark::State& state) {
  const WedgeScene& w = wedgeScene();
  if (w.eye_inside != 0) {
    state.SkipWithError("a wedge holds the eye: this case draws front faces only");
    return;
  }
  PenumbraWedgeFrame frame(static_cast<int>(state.range(0)));
  for (auto _ : state)
    frame.run();
  const std::vector<int> d = frame.differences();
  if (std::all_of(d.begin(), d.end(), [](int v) { return v == 0; }))
    state.SkipWithError("the wedges changed no pixel");
  // The counts, from a frame that counts (the timed one runs without).
  const raster::DrawCounters counted = PenumbraWedgeFrame(1, true).run();
  state.counters["fragments_rasterized"] = static_cast<double>(counted.fragments_rasterized);
  state.counters["fragments_shaded"] = static_cast<double>(counted.fragments_shaded);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(w.constants.size()));
}

void llvmpipeWedgePass(benchmark::State& state) {
  const WedgeScene& w = wedgeScene();
  peer::OsMesaPeer gl(kWedgeSize, kWedgeSize);
  gl.useTarget(raster::ColorFormat::R32F);
  const uint8_t black[4] = {0, 0, 0, 0};
  gl.clear(black, 1.0f, 0);
  gl.draw(pipeline::depthPrepassState(false), w.prepass_clip, {}, w.prepass_indices);
  uploadDepth(gl);
  gl.useFragmentProgram(kWedgeGlsl);
  gl.setUniformMatrix("inv_vp", std::span<const float, 16>(w.settings.inverse_vp));
  gl.setUniform(gl.uniformLocation("eye"), glm::vec4(w.settings.eye, 1.0f));
  gl.setUniform(gl.uniformLocation("size"), glm::vec4(kWedgeSize, kWedgeSize, 0.0f, 0.0f));
  gl.setUniform("k", kFullLight);
  const WedgeUniforms at{{gl.uniformLocation("plane0"), gl.uniformLocation("plane1"),
                          gl.uniformLocation("plane2"), gl.uniformLocation("plane3")},
                         gl.uniformLocation("inv_sides"),
                         gl.uniformLocation("edge")};
  const raster::PipelineState s = wedgeState();
  for (auto _ : state) {
    gl.clearColor(glm::vec4(0.0f));
    for (size_t i = 0; i < w.constants.size(); ++i) {
      setWedgeUniforms(gl, at, w.constants[i]);
      gl.draw(s, w.wedge_clip[i], {}, w.wedge_indices[i]);
    }
    gl.finish();
  }
  std::vector<float> li;
  for (uint32_t bits : gl.readChannels(raster::ColorFormat::R32F))
    li.push_back(std::bit_cast<float>(bits));
  const Agreement a = compareWithPenumbra(li);
  state.counters["pixels_changed"] = static_cast<double>(a.changed);
  state.counters["pixels_off"] = static_cast<double>(a.off);
  if (a.changed == 0 || a.off * 100 > a.changed)
    state.SkipWithError("llvmpipe's light intensities are not penumbra's (pixels_off)");
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(w.constants.size()));
}

}  // namespace bench
