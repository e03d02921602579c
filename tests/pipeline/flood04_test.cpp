// flood04 (Arvo, Hirvikorpi & Tyystjärvi 2004): the cap's arithmetic at its
// edges, the line through an occluder point, the coverage texture's texels,
// the enlarged frame's pixel mapping, and on rendered frames: the flood
// stops when it converges, the boundary verification keeps false boundary
// pixels out, drawing only the changed rectangle gives the same bytes with
// less work, and the twin splits the error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pipeline/frame/technique.hpp"
#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/scene/scene.hpp"
#include "pipeline/techniques/flood04/coverage_texture.hpp"
#include "pipeline/techniques/flood04/flood_frame.hpp"
#include "raster/texel.hpp"
#include "shaders_cpp/flood04/flood_visibility.hpp"
#include "shaders_cpp/gpu_math.hpp"
#include "shaders_cpp/shadow_map.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

pipeline::Scene shipped(const std::string& name) {
  return pipeline::loadScene(testing_support::dataPath("scenes/" + name + ".json"));
}

const pipeline::PassRecord* passNamed(const pipeline::RenderResult& r, const std::string& name) {
  for (const pipeline::PassRecord& p : r.passes)
    if (p.name == name) return &p;
  return nullptr;
}

std::string noteOf(const pipeline::RenderResult& r, const std::string& name) {
  for (const pipeline::PassRecord& p : r.passes)
    for (const auto& [n, v] : p.notes)
      if (n == name) return v;
  return "";
}

// cap(u) = (acos u - u sqrt(1 - u^2)) / pi: 1/2 at the centre, 0 at and past
// the rim; at u = 1/2, (pi/3 - sqrt(3)/4) / pi = 0.19550110 by hand.
TEST(FloodVisibility, TheCapAtItsEdges) {
  using pipeline::deterministicAtan2;
  EXPECT_EQ(shaders::capFraction(0.0, deterministicAtan2), 0.5);
  EXPECT_EQ(shaders::capFraction(1.0, deterministicAtan2), 0.0);
  EXPECT_EQ(shaders::capFraction(1.5, deterministicAtan2), 0.0);
  EXPECT_NEAR(shaders::capFraction(0.5, deterministicAtan2), 0.19550110, 1e-8);
  // The program's float form: 1/2 exactly at 0 (atan2Approx(1, 0) / pi), the
  // polynomial's error elsewhere (within 1e-5 of the cap).
  EXPECT_EQ(shaders::capFraction(0.0f, shaders::atan2Approx), 0.5f);
  EXPECT_NEAR(shaders::capFraction(0.5f, shaders::atan2Approx), 0.19550110f, 1e-5f);
  EXPECT_EQ(shaders::floodVisibility(0.25, true), 0.25);
  EXPECT_EQ(shaders::floodVisibility(0.25, false), 0.75);
}

// P 2 below the light's centre, Q at (0.5, -1, 0): t = 4 / (4 - 2) = 2, so
// X = P + 2 (Q - P) = (1, 0, 0), at u = 1/2 of a light of radius 2 and on the
// rim of one of radius 1 (a miss: the flood stops there). A Q behind P
// (farther from the light) sends the line away: a miss.
TEST(FloodVisibility, TheLineThroughTheOccluderMeetsTheLightsPlane) {
  const glm::dvec3 p(0.0, -2.0, 0.0), q(0.5, -1.0, 0.0);
  const shaders::FloodLine<double> line = shaders::floodLine(p, q, 2.0);
  EXPECT_TRUE(line.meets);
  EXPECT_EQ(line.x, glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(line.u, 0.5);
  EXPECT_FALSE(shaders::floodLine(p, q, 1.0).meets);
  EXPECT_FALSE(shaders::floodLine(p, glm::dvec3(0.0, -3.0, 0.0), 2.0).meets);
  EXPECT_FALSE(shaders::floodLine(p, q, 0.0).meets);  // a point light: no penumbra
  // The plane frame: X lies in the plane, so its frame coordinates keep its length.
  const glm::dvec2 xy = shaders::planeCoordinates(p, line.x, 2.0);
  EXPECT_NEAR(glm::length(xy), 0.5, 1e-15);
}

// Texel (i, j) of the N x N table holds cap(|centre|), rounded once: at N =
// 4, texel (1, 1)'s centre is (-1/4, -1/4), u = sqrt(2)/4, and the corner
// texel's centre (-3/4, -3/4) lies past the rim (0).
TEST(FloodCoverageTexture, TexelsHoldTheCapAtTheirCentres) {
  const auto table =
      pipeline::floodCoverageTable(4, raster::ColorFormat::R32F, raster::referenceModel());
  auto at = [&](int i, int j) {
    return raster::decodeTexel(table->format(), table->row(j) + 4 * i)[0];
  };
  const double u = std::sqrt(2.0) / 4.0;
  const double cap = (std::acos(u) - u * std::sqrt(1.0 - u * u)) / pipeline::kPi;  // test only
  EXPECT_NEAR(at(1, 1), cap, 1e-7);
  EXPECT_EQ(at(1, 1), at(2, 2));  // symmetric
  EXPECT_EQ(at(0, 0), 0.0f);
  const auto bytes =
      pipeline::floodCoverageTable(4, raster::ColorFormat::R8_UNORM, raster::referenceModel());
  EXPECT_EQ(bytes->row(1)[1], static_cast<uint8_t>(std::nearbyint(cap * 255.0)));
}

// The enlarged frustum puts every point m pixels right of and below where
// the camera's image has it (section 3.2), so the resolve reads (x + m, y + m).
TEST(FloodFrame, TheEnlargedImageHoldsTheFrameMPixelsIn) {
  const pipeline::Scene s = shipped("default");
  const int w = 160, h = 96, m = 12;
  const pipeline::Mat4 vp = pipeline::viewProjection(s.camera, w, h);
  const pipeline::Mat4 big = pipeline::enlargedViewProjection(vp, w, h, m);
  for (const glm::dvec3 p : {glm::dvec3(0.1, 0.2, 0.0), glm::dvec3(-0.4, 0.0, 0.3)}) {
    auto pixel = [&](const pipeline::Mat4& mat, int width, int height) {
      double c[4];
      for (int r = 0; r < 4; ++r)
        c[r] = mat[r] * p.x + mat[4 + r] * p.y + mat[8 + r] * p.z + mat[12 + r];
      return glm::dvec2((c[0] / c[3] * 0.5 + 0.5) * width, (0.5 - c[1] / c[3] * 0.5) * height);
    };
    const glm::dvec2 a = pixel(vp, w, h), b = pixel(big, w + 2 * m, h + 2 * m);
    EXPECT_NEAR(b.x - a.x, m, 1e-9);
    EXPECT_NEAR(b.y - a.y, m, 1e-9);
  }
}

// The occluder maps are hard-sm's cube maps with a colour target added:
// the depth bits are the depth-only maps' (hard-sm, pcf and accum keep
// theirs), and each covered texel holds its occluder point relative to the
// light, inside the face's 90-degree frustum.
TEST(Flood04, OccluderCoordinatesLeaveTheMapsDepthAsItWas) {
  const pipeline::Scene s = shipped("default");
  const pipeline::SceneGeometry g = pipeline::buildSceneGeometry(s, 32, 32);
  raster::Device device({.threads = 2});
  raster::DepthStencilSurface ds(32, 32, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::Framebuffer fb;
  fb.depth_stencil = &ds;
  raster::ColorSurface v(32, 32, raster::ColorFormat::R32F);
  const pipeline::ParamValues params =
      pipeline::resolveParams(pipeline::findTechnique("flood04")->info(), {}, {}, "test");
  pipeline::PassLog log;
  pipeline::VisibilityPass pass{s, g, 0, device, fb, v, params, log, nullptr};
  pipeline::CubeShadowMapOptions o = pipeline::CubeShadowMapOptions::parse(params);
  o.size = 64;
  const glm::dvec3 light = s.lights[0].center;
  const pipeline::CubeShadowMaps plain = pipeline::renderCubeShadowMaps(pass, light, o);
  const raster::ColorFormat f = raster::ColorFormat::RGBA32F;
  const pipeline::CubeShadowMaps coords = pipeline::renderCubeShadowMaps(pass, light, o, &f);
  ASSERT_EQ(coords.coords.size(), 6u);
  int covered = 0;
  for (int face = 0; face < 6; ++face) {
    for (int j = 0; j < 64; ++j) {
      for (int i = 0; i < 64; ++i) {
        const float d = plain.faces[face]->depthAt(i, j);
        ASSERT_EQ(d, coords.faces[face]->depthAt(i, j)) << face << " " << i << " " << j;
        const glm::vec4 q = raster::decodeTexel(f, coords.coords[face]->row(j) + 16 * i);
        ASSERT_EQ(q.a != 0.0f, d < 1.0f) << face << " " << i << " " << j;
        if (q.a == 0.0f) continue;
        ++covered;
        EXPECT_EQ(shaders::cubeFaceIndex(glm::vec3(q)), face);
      }
    }
  }
  EXPECT_GT(covered, 100);
}

// With no pass limit in reach the flood stops on its own, and says so; a
// fixed count runs every pass. Drawing only the rectangle of the last
// pass's new pixels gives the same bytes as full-screen passes, with fewer
// fragments shaded (the work skipped, counted).
TEST(Flood04, StopsWhenConvergedAndSkipsWhatCannotChange) {
  const pipeline::Scene s = shipped("default");
  pipeline::RenderResult conv, fixed, full;
  const std::vector<float> v =
      testing_support::renderTechniqueV(s, "flood04", {{"passes", "400"}}, 96, &conv);
  const uint64_t ran = testing_support::techniqueCounter(conv, "passes_run");
  EXPECT_GT(ran, 1u);
  EXPECT_LT(ran, 400u);
  EXPECT_EQ(noteOf(conv, "stop"),
            "converged: no new line met the light in pass " + std::to_string(ran));
  const std::vector<float> vf = testing_support::renderTechniqueV(
      s, "flood04", {{"passes", std::to_string(ran + 5)}, {"stop", "fixed"}}, 96, &fixed);
  EXPECT_EQ(testing_support::techniqueCounter(fixed, "passes_run"), ran + 5);
  EXPECT_EQ(noteOf(fixed, "stop"), "fixed: " + std::to_string(ran + 5) + " passes");
  const std::string list =
      noteOf(fixed, "new_pixels_per_pass");  // one entry a pass, 0 past the end
  EXPECT_EQ(static_cast<uint64_t>(std::count(list.begin(), list.end(), ',')), ran + 4) << list;
  EXPECT_TRUE(list.ends_with(", 0, 0, 0, 0, 0, 0")) << list;
  EXPECT_EQ(vf, v);  // the extra passes found nothing to spread
  const std::vector<float> vfull = testing_support::renderTechniqueV(
      s, "flood04", {{"passes", "400"}, {"skip_unchanged", "false"}}, 96, &full);
  EXPECT_EQ(vfull, v);
  ASSERT_NE(passNamed(conv, "flood fill"), nullptr);
  ASSERT_NE(passNamed(full, "flood fill"), nullptr);
  const uint64_t skipped = passNamed(conv, "flood fill")->counters.fragments_shaded;
  const uint64_t whole = passNamed(full, "flood fill")->counters.fragments_shaded;
  EXPECT_EQ(whole, ran * static_cast<uint64_t>((96 + 16) * (96 + 16)));
  EXPECT_LT(skipped * 4, whole);
  EXPECT_EQ(testing_support::techniqueCounter(conv, "pixels_processed"),
            testing_support::techniqueCounter(full, "pixels_processed"));
}

// The paper's Figure 3 (scene false_boundary): ground pixels in a plate's
// hard shadow beside the outline of a lit ball in front of it are inner
// pixels with lit neighbours, but their occluding texels lie inside the
// plate. Verification keeps them out of the flood (they are the only
// boundary pixels it drops, all of them here), and the frame is closer to
// the ray-traced reference for it.
TEST(Flood04, VerificationKeepsFalseBoundariesOut) {
  const pipeline::Scene s = shipped("false_boundary");
  const int size = 128;
  pipeline::RenderResult on, off;
  const std::vector<float> v_on = testing_support::renderTechniqueV(s, "flood04", {}, size, &on);
  const std::vector<float> v_off =
      testing_support::renderTechniqueV(s, "flood04", {{"verify", "false"}}, size, &off);
  const uint64_t dropped =
      testing_support::techniqueCounter(on, "boundary_candidates_not_silhouette");
  EXPECT_GT(dropped, 50u);
  EXPECT_EQ(testing_support::techniqueCounter(off, "boundary_pixels"),
            testing_support::techniqueCounter(on, "boundary_pixels") + dropped);
  pipeline::ReferenceOptions ro;
  ro.samples = 64;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, size, size, ro);
  const double rmse_on =
      pipeline::compareVisibility(v_on, ref.visibility, ref.receiver).receivers.rmse;
  const double rmse_off =
      pipeline::compareVisibility(v_off, ref.visibility, ref.receiver).receivers.rmse;
  EXPECT_LT(rmse_on, rmse_off - 0.002) << rmse_on << " " << rmse_off;
}

// The twin is the same algorithm: the same flood length, V within the
// buffers' rounding and the float points' classification of the emulated
// passes (receivers RMSE below 0.03 at 128^2), and every V in [0, 1].
TEST(Flood04, TheTwinRunsTheSameFloodInDouble) {
  const pipeline::Scene s = shipped("default");
  pipeline::RenderResult emulated, exact;
  const std::vector<float> ve = testing_support::renderTechniqueV(s, "flood04", {}, 128, &emulated);
  const std::vector<float> vx =
      testing_support::renderTechniqueV(s, "flood04", {{"arithmetic", "exact"}}, 128, &exact);
  EXPECT_EQ(testing_support::techniqueCounter(exact, "passes_run"),
            testing_support::techniqueCounter(emulated, "passes_run"));
  EXPECT_EQ(noteOf(exact, "stop"), noteOf(emulated, "stop"));
  const std::vector<uint8_t> all(ve.size(), 1);
  const pipeline::VisibilityMetrics m = pipeline::compareVisibility(ve, vx, all);
  EXPECT_GT(m.receivers.differing, 0u);
  EXPECT_LT(m.receivers.rmse, 0.03);
  for (const float x : vx) {
    EXPECT_GE(x, 0.0f);
    EXPECT_LE(x, 1.0f);
  }
}

}  // namespace
