#include "pipeline/techniques/ssv03.hpp"

#include <atomic>
#include <memory>

#include <glm/geometric.hpp>

#include "pipeline/coverage_tables.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/ssv_wedges.hpp"
#include "pipeline/techniques/hard_sv.hpp"
#include "pipeline/techniques/shadow_maps.hpp"
#include "pipeline/wedges.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/soft_shadow_volume.hpp"

namespace pipeline {

const TechniqueInfo& SoftShadowVolumes2003::info() const {
  static const TechniqueInfo kInfo{
      "ssv03",
      "optimized soft shadow volumes into carry-packed 8-bit targets",
      "Assarsson, Dougherty, Mounier & Akenine-Moller, An Optimized Soft Shadow Volume Algorithm "
      "with Real-Time Performance, Graphics Hardware 2003",
      {{"program",
        ParamSpec::Type::Choice,
        "analytic",
        0,
        0,
        {"analytic", "lut"},
        "the edge's coverage in float32 (analytic) or through the paper's tables (atan2 cube map "
        "and sector table, sampled with the GPU's bilinear filtering)"},
       {"angle_filter",
        ParamSpec::Type::Choice,
        "bilinear",
        0,
        0,
        {"bilinear", "nearest"},
        "lut: filtering of the atan2 cube map; bilinear blends across atan2's jump at angle pi "
        "(the -X face's middle rows), nearest does not but rounds the angle to the texel"},
       {"target",
        ParamSpec::Type::Choice,
        "packed",
        0,
        0,
        {"packed", "float32"},
        "V-buffer targets: two RGBA8 with carry bits above the data bits (the paper's), or R32F"},
       {"channels",
        ParamSpec::Type::Int,
        4,
        1,
        4,
        {},
        "packed: channels the value is split over (R least significant)"},
       {"carry_bits",
        ParamSpec::Type::Int,
        5,
        1,
        7,
        {},
        "packed: bits reserved for carries in each 8-bit channel (the data bits are the rest: the "
        "paper's 5 + 3 over 4 channels is a 12-bit value; its older scheme is channels=1 "
        "carry_bits=2)"},
       {"culling",
        ParamSpec::Type::Bool,
        true,
        0,
        0,
        {},
        "the paper's two-pass stencil culling per wedge half (else front faces with depth LESS "
        "and the program tests the half's planes)"},
       {"wedges",
        ParamSpec::Type::Choice,
        "tight",
        0,
        0,
        {"tight", "sphere"},
        "rect lights: wedges from the light's pyramids, or from the sphere through its corners"},
       {"positions",
        ParamSpec::Type::Choice,
        "half",
        0,
        0,
        {"half", "float"},
        "the receivers' world positions as RGBA16F (the paper's) or RGBA32F"},
       {"split",
        ParamSpec::Type::Int,
        1,
        1,
        4,
        {},
        "rect lights: split into n x n smaller lights, V averaged (the paper's section 5.2)"}}};
  return kInfo;
}

namespace {

struct Targets {
  raster::ColorSurface inner, outer;
  Targets(int w, int h, raster::ColorFormat f) : inner(w, h, f), outer(w, h, f) {}
};

shaders::SsvLight programLight(const SoftShadowLight& l) {
  shaders::SsvLight p;
  p.rect = l.rect;
  p.center = glm::vec3(l.center);
  p.radius = static_cast<float>(l.radius);
  if (l.rect) {
    p.half_u = static_cast<float>(glm::length(l.half_u));
    p.half_v = static_cast<float>(glm::length(l.half_v));
    p.u = glm::vec3(glm::normalize(l.half_u));
    p.v = glm::vec3(glm::normalize(l.half_v));
  }
  return p;
}

// The counters of the halves drawn for one light.
struct HalfCounts {
  uint64_t shaded = 0, inside = 0, nonzero = 0, non_finite = 0, halves = 0, eye_inside = 0;
};

// One light's V into `out` (R32F): hard volumes, wedge halves, resolve.
void softShadowsOfLight(VisibilityPass& pass, const SoftShadowLight& light,
                        const raster::Texture& positions, raster::ColorSurface& out) {
  HalfCounts totals;
  SoftShadowWedgeStats wedge_totals;
  const int w = pass.visibility.width(), h = pass.visibility.height();
  const bool packed = pass.params.choice("target") == "packed";
  const int channels = pass.params.integer("channels");
  const int data_bits = 8 - pass.params.integer("carry_bits");
  if (packed && channels * data_bits > 24)
    throw InputError(
        "ssv03: channels x (8 - carry_bits) must be at most 24 bits (float32's exact "
        "integers), got " +
        std::to_string(channels * data_bits));
  Targets targets(w, h, packed ? raster::ColorFormat::RGBA8_UNORM : raster::ColorFormat::R32F);
  targets.inner.clearColor(glm::vec4(0.0f));
  targets.outer.clearColor(glm::vec4(0.0f));
  const raster::ColorSurface split = splitTable(packed ? channels : 1, packed ? data_bits : 1);
  const raster::Texture split_texture = raster::Texture::tex1D(split);

  // The hard shadow from c as the paper's V-buffer counts it: every volume
  // face that counts (z-pass: in front of the receiver; z-fail: behind it)
  // adds the whole light (max) to the outer target where it enters the
  // volume and to the inner target where it leaves, so V starts at
  // 1 - (the signed count) and the overlap of several loops adds up.
  pass.log.begin("hard shadow volumes (the umbra)");
  pass.framebuffer.depth_stencil->clearStencil(0);
  {
    const VolumeCounting counting = chooseVolumeCounting(pass, "auto", light.center);
    ShadowVolumeStorage storage;
    prepareShadowVolumes(pass, light.center, 0.0, counting, storage);
    const glm::vec4 full =
        packed ? split_texture.fetch(1023, 0) : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
    raster::PipelineState faces;
    faces.rasterizer.depth_clamp = true;
    faces.depth_stencil.depth_test = true;
    faces.depth_stencil.depth_write = false;
    // z-fail's faces count where LESS fails: GREATER_EQUAL passes exactly there.
    faces.depth_stencil.depth_func = counting == VolumeCounting::ZPass
                                         ? raster::CompareFunc::Less
                                         : raster::CompareFunc::GreaterEqual;
    faces.blend[0] = raster::BlendState::additive();
    pass.device.beginBatch();
    for (int side = 0; side < 2; ++side) {
      // z-pass: front faces enter (outer), back faces leave (inner); z-fail
      // counts the back faces behind the receiver as entering.
      const bool front = (side == 0) == (counting == VolumeCounting::ZPass);
      faces.rasterizer.cull = front ? raster::CullMode::Back : raster::CullMode::Front;
      raster::Framebuffer fb = pass.framebuffer;
      fb.color[0] = side == 0 ? &targets.outer : &targets.inner;
      for (size_t i = 0; i < storage.clip.size(); ++i) {
        if (!pass.scene.objects[i].casts) continue;
        pass.device.draw(fb, faces, std::span<const glm::vec4>(storage.clip[i]),
                         std::span<const uint32_t>(storage.indices[i]),
                         shaders::ClipPositionVertex{}, shaders::ConstantColor{full});
      }
    }
    pass.log.add(pass.device.submitBatch());
  }
  pass.log.end({{"inner", &targets.inner, nullptr}, {"outer", &targets.outer, nullptr}});

  pass.log.begin("wedge halves");
  const WedgeBounds bounds = wedgeBounds(pass.scene, light.center);
  SoftShadowWedgeOptions options;
  options.tight_rect = pass.params.choice("wedges") == "tight";
  std::vector<SoftShadowWedge> wedges;
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    SoftShadowWedgeStats st;
    std::vector<SoftShadowWedge> more =
        buildSoftShadowWedges(pass.scene.objects[i].mesh, pass.geometry.objects[i].adjacency, light,
                              bounds, pass.scene.camera.eye, options, &st);
    wedges.insert(wedges.end(), std::make_move_iterator(more.begin()),
                  std::make_move_iterator(more.end()));
    wedge_totals.silhouette_edges += st.silhouette_edges;
    wedge_totals.wedges += st.wedges;
    wedge_totals.dropped_radial += st.dropped_radial;
    wedge_totals.moved_ends += st.moved_ends;
    wedge_totals.through_light += st.through_light;
    wedge_totals.open_ends += st.open_ends;
    wedge_totals.triangles += st.triangles;
  }

  shaders::SsvSettings settings;
  settings.light = programLight(light);
  settings.lut = pass.params.choice("program") == "lut";
  settings.packed = packed;
  settings.positions = &positions;
  settings.split = &split_texture;
  const raster::Texture sector_texture =
      raster::Texture::tex2D(light.rect ? squareSectorTable() : sphereSectorTable());
  settings.tables.angle_cube = &angleCubeMap().texture;
  settings.tables.sector = &sector_texture;
  if (pass.params.choice("angle_filter") == "nearest")
    settings.tables.angle_sampler.filter = raster::Filter::Nearest;
  const bool culling = pass.params.boolean("culling");

  raster::PipelineState mark;  // front faces in front of the receiver: stencil 1
  mark.rasterizer.cull = raster::CullMode::Back;
  mark.rasterizer.depth_clamp = true;
  mark.depth_stencil.depth_test = true;
  mark.depth_stencil.depth_write = false;
  mark.depth_stencil.depth_func = raster::CompareFunc::Less;
  mark.depth_stencil.stencil_test = true;
  mark.depth_stencil.front.pass = raster::StencilOp::Replace;
  mark.depth_stencil.front.ref = 1;
  mark.depth_stencil.back = mark.depth_stencil.front;
  mark.color_write_mask[0] = 0;
  raster::PipelineState shade;  // back faces behind the receiver where stencil is 1
  shade.rasterizer.cull = raster::CullMode::Front;
  shade.rasterizer.depth_clamp = true;
  shade.depth_stencil.depth_test = true;
  shade.depth_stencil.depth_write = false;
  shade.depth_stencil.depth_func = raster::CompareFunc::Greater;
  shade.depth_stencil.stencil_test = true;
  shade.depth_stencil.front.func = raster::CompareFunc::Equal;
  shade.depth_stencil.front.ref = 1;
  shade.depth_stencil.front.pass = raster::StencilOp::Zero;
  shade.depth_stencil.front.depth_fail = raster::StencilOp::Zero;
  shade.depth_stencil.back = shade.depth_stencil.front;
  shade.blend[0] = raster::BlendState::additive();
  raster::PipelineState shade_eye_inside = shade;  // no front faces to mark
  shade_eye_inside.depth_stencil.stencil_test = false;
  raster::PipelineState unculled;  // front faces in front of the receiver, planes in the program
  unculled.rasterizer.cull = raster::CullMode::Back;
  unculled.rasterizer.depth_clamp = true;
  unculled.depth_stencil.depth_test = true;
  unculled.depth_stencil.depth_write = false;
  unculled.depth_stencil.depth_func = raster::CompareFunc::Less;
  unculled.blend[0] = raster::BlendState::additive();

  const size_t halves = wedges.size() * 2;
  std::vector<shaders::SsvHalfConstants> constants(halves);
  std::vector<std::vector<glm::vec4>> clip(halves);
  std::vector<shaders::SsvEdgeProgram> programs(halves);
  const auto counts = std::make_unique<std::atomic<uint64_t>[]>(halves * shaders::kSsvCounts);
  raster::Framebuffer stencil_only = pass.framebuffer;
  pass.device.beginBatch();
  for (size_t i = 0; i < wedges.size(); ++i) {
    for (int half = 0; half < 2; ++half) {
      const size_t k = 2 * i + half;
      const SoftShadowWedge& wedge = wedges[i];
      shaders::SsvHalfConstants& c = constants[k];
      c.e0 = glm::vec3(wedge.e0);
      c.e1 = glm::vec3(wedge.e1);
      const std::vector<WedgePlane> planes = wedge.halfPlanes(half);
      c.plane_count = static_cast<int>(std::min<size_t>(planes.size(), shaders::kMaxHalfPlanes));
      for (int p = 0; p < c.plane_count; ++p)
        c.planes[p] = glm::vec4(glm::vec3(planes[p].n), static_cast<float>(planes[p].d));
      c.test_inside = !culling || wedge.eye_inside[half];
      totals.eye_inside += wedge.eye_inside[half];
      for (const glm::dvec3& q : wedge.halves[half])
        clip[k].push_back(pass.geometry.toClip(glm::vec3(q)));
      shaders::SsvEdgeProgram& fs = programs[k];
      fs.settings = &settings;
      fs.half = &c;
      fs.counts = &counts[k * shaders::kSsvCounts];
      fs.textures = {&positions, &split_texture, settings.tables.angle_cube, &sector_texture};
      raster::Framebuffer target = pass.framebuffer;
      target.color[0] = half == 0 ? &targets.inner : &targets.outer;
      const std::span<const glm::vec4> tris(clip[k]);
      if (!culling) {
        pass.device.draw(target, unculled, tris, shaders::ClipPositionVertex{}, fs);
      } else if (wedge.eye_inside[half]) {
        pass.device.draw(target, shade_eye_inside, tris, shaders::ClipPositionVertex{}, fs);
      } else {
        pass.device.draw(stencil_only, mark, tris, shaders::ClipPositionVertex{},
                         raster::NullFragment{});
        pass.device.draw(target, shade, tris, shaders::ClipPositionVertex{}, fs);
      }
    }
  }
  pass.log.add(pass.device.submitBatch());
  for (size_t k = 0; k < halves; ++k) {
    totals.shaded += counts[k * shaders::kSsvCounts + shaders::kSsvShaded].load();
    totals.inside += counts[k * shaders::kSsvCounts + shaders::kSsvInside].load();
    totals.nonzero += counts[k * shaders::kSsvCounts + shaders::kSsvNonZero].load();
    totals.non_finite += counts[k * shaders::kSsvCounts + shaders::kSsvNonFinite].load();
  }
  totals.halves += halves;
  pass.log.count("wedges", wedges.size());
  pass.log.count("halves_with_the_eye_inside", totals.eye_inside);
  pass.log.count("half_fragments_shaded", totals.shaded);
  pass.log.count("half_fragments_inside", totals.inside);
  pass.log.count("half_fragments_nonzero", totals.nonzero);
  pass.log.count("non_finite_terms", totals.non_finite);
  pass.log.count("edges_through_light", wedge_totals.through_light);
  pass.log.count("open_wedge_ends", wedge_totals.open_ends);
  pass.log.count("radial_edges_dropped", wedge_totals.dropped_radial);
  pass.log.end({{"inner", &targets.inner, nullptr}, {"outer", &targets.outer, nullptr}});

  pass.log.begin("resolve");
  const raster::Texture inner = raster::Texture::tex2D(targets.inner);
  const raster::Texture outer = raster::Texture::tex2D(targets.outer);
  shaders::SsvResolve resolve;
  resolve.inner = &inner;
  resolve.outer = &outer;
  resolve.packed = packed;
  resolve.channels = channels;
  resolve.data_bits = data_bits;
  resolve.textures = {&inner, &outer};
  drawReceivers(pass, out, raster::PipelineState{}, resolve);
  pass.log.end({{"V", &out, nullptr}});
}

}  // namespace

void SoftShadowVolumes2003::computeVisibility(VisibilityPass& pass) const {
  const Light& scene_light = pass.scene.lights[pass.light];
  if (scene_light.isPoint()) {  // hard shadows, as for the wedges
    pass.log.begin("shadow volumes (point light)");
    ShadowVolumeStorage storage;
    pass.device.beginBatch();
    recordShadowVolumes(pass, scene_light.center, 0.0,
                        chooseVolumeCounting(pass, "auto", scene_light.center), storage);
    pass.log.add(pass.device.submitBatch());
    pass.log.end();
    markStencilShadowed(pass);
    return;
  }
  const int n = pass.params.integer("split");
  const bool rect = scene_light.type == LightType::Rect;
  if (n > 1 && !rect)
    throw InputError("ssv03: split needs a rect light (light " + std::to_string(pass.light) +
                     " is a sphere)");
  const int w = pass.visibility.width(), h = pass.visibility.height();

  pass.log.begin("receiver positions");
  const bool half = pass.params.choice("positions") == "half";
  raster::ColorSurface positions(
      w, h, half ? raster::ColorFormat::RGBA16F : raster::ColorFormat::RGBA32F);
  positions.clearColor(glm::vec4(0.0f));
  drawReceivers(pass, positions, raster::PipelineState{}, shaders::WorldPosition{});
  pass.log.end({{"positions", &positions, nullptr}});
  const raster::Texture position_texture = raster::Texture::tex2D(positions);

  auto lightAt = [&](int i, int j) {
    SoftShadowLight l;
    l.rect = rect;
    l.radius = scene_light.radius;
    l.half_u = scene_light.half_u / static_cast<double>(n);
    l.half_v = scene_light.half_v / static_cast<double>(n);
    l.center = scene_light.center + (2.0 * i + 1.0 - n) / n * scene_light.half_u +
               (2.0 * j + 1.0 - n) / n * scene_light.half_v;
    return l;
  };
  if (n == 1) {
    softShadowsOfLight(pass, lightAt(0, 0), position_texture, pass.visibility);
  } else {
    raster::ColorSurface sum(w, h, raster::ColorFormat::R32F);
    sum.clearColor(glm::vec4(0.0f));
    raster::ColorSurface part(w, h, raster::ColorFormat::R32F);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        part.clearColor(glm::vec4(0.0f));
        softShadowsOfLight(pass, lightAt(i, j), position_texture, part);
        pass.log.begin("sum of the split lights");
        const raster::Texture source = raster::Texture::tex2D(part);
        shaders::CopyTexel add;
        add.source = &source;
        add.scale = 1.0f / static_cast<float>(n * n);
        add.textures = {&source};
        raster::PipelineState blend;
        blend.blend[0] = raster::BlendState::additive();
        drawReceivers(pass, sum, blend, add);
        pass.log.end();
      }
    }
    pass.log.begin("visibility");
    const raster::Texture source = raster::Texture::tex2D(sum);
    shaders::CopyTexel copy;
    copy.source = &source;
    copy.textures = {&source};
    drawReceivers(pass, pass.visibility, raster::PipelineState{}, copy);
    pass.log.end({{"V", &pass.visibility, nullptr}});
  }
}

}  // namespace pipeline
