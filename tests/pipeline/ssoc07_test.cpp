// ssoc07 (Mo, Popescu & Wyman 2007): the arithmetic at its edges (d_max's
// three ranges, the intensity's ends and middle, the case packing, the
// distortion texel's trims), the cube's lookups across a face's edge, and on
// rendered frames: no light radius gives hard-sm's bytes, a plate's penumbra
// matches the ray-traced reference, the chain's cases are counted, and the
// twin splits the error.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/frame/technique.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/scene.hpp"
#include "pipeline/techniques/ssoc07/distortion_edges.hpp"
#include "pipeline/techniques/ssoc07/ssoc_cube.hpp"
#include "shaders_cpp/ssoc07/ssoc_distortion.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

// A square plate 1 above the ground, the light 3 above it on the plate's
// axis, the camera looking straight down: on the -Y face's axis.
pipeline::Scene plateScene(double radius) {
  const std::string box = testing_support::dataPath("meshes/box.drc");
  const std::string plane = testing_support::dataPath("meshes/plane.drc");
  return pipeline::parseScene(R"({
    "camera": {"eye": [0.0, 6.0, 0.001], "target": [0.0, 0.0, 0.0], "up": [0.0, 0.0, -1.0],
               "fov_y": 30.0, "near": 0.05, "far": 100.0},
    "lights": [{"type": "sphere", "center": [0.0, 4.0, 0.0], "radius": )" +
                                  std::to_string(radius) + R"(}],
    "objects": [
      {"name": "plate", "mesh": ")" +
                                  box + R"(", "receives": false,
       "transform": {"scale": [1.0, 0.02, 1.0], "translate": [0.0, 1.0, 0.0]}},
      {"name": "ground", "mesh": ")" +
                                  plane + R"(", "casts": false}]})",
                              "plate", "/");
}

using Texel = shaders::DistortionTexel<double>;

// z_near 2, z_far 4, r 1/2: d_f = 2 r (1/2 - 1/4) = 1/4. In front of the
// silhouette nothing is distorted; between, (1/2 - 1/p_z) / (1/4) x d_f
// (p_z = 3: 1/6); past z_far, d_f. On the silhouette t = 1/2 and I = 1/2;
// d_max / 2 outside, I = 1; d_max / 2 inside, I = 0; a quarter of d_max
// outside at z_far: d = 1/16, t = 3/4, I = (9/16)(3 - 3/2) = 27/32.
TEST(SsocDistortion, MaxDistortionAndIntensityAtTheirEdges) {
  const Texel e{true, {0.0, 0.0}, {1.0, 0.0}, 2.0, 4.0};
  const auto at = [&](double s, double p_z) {
    return shaders::edgePenumbra(e, glm::dvec2(s, 0.0), p_z, 0.5, false);
  };
  EXPECT_EQ(at(0.0, 1.0).intensity, 1.0);
  EXPECT_EQ(at(0.0, 1.0).distortion, 0.0);
  EXPECT_EQ(at(-0.1, 2.0).intensity, 1.0);  // p_z = z_near: still in front
  EXPECT_EQ(at(0.0, 4.0).distortion, 0.125);
  EXPECT_EQ(at(0.0, 8.0).distortion, 0.125);
  EXPECT_NEAR(at(0.0, 3.0).distortion, 1.0 / 12.0, 1e-16);
  EXPECT_EQ(at(0.0, 4.0).intensity, 0.5);
  EXPECT_EQ(at(0.125, 4.0).intensity, 1.0);
  EXPECT_EQ(at(0.125, 4.0).distortion, 0.0);
  EXPECT_EQ(at(-0.125, 4.0).intensity, 0.0);
  EXPECT_EQ(at(-0.125, 4.0).distortion, 0.25);
  EXPECT_EQ(at(0.0625, 4.0).intensity, 27.0 / 32.0);
  // No depth discontinuity (z_far <= z_near): no penumbra.
  EXPECT_EQ(shaders::edgePenumbra(Texel{true, {}, {1.0, 0.0}, 2.0, 2.0}, glm::dvec2(-0.1, 0.0), 4.0,
                                  0.5, false)
                .intensity,
            1.0);
  // The facing disk: on the axis the paper's r; at u = (1, 0) across n =
  // (1, 0), r / sqrt(1 - 1/2) = sqrt(2) r; along the edge, r.
  EXPECT_EQ(shaders::imageRadius(0.5, true, glm::dvec2(0.0), glm::dvec2(1.0, 0.0)), 0.5);
  EXPECT_NEAR(shaders::imageRadius(0.5, true, glm::dvec2(1.0, 0.0), glm::dvec2(1.0, 0.0)),
              0.5 * std::sqrt(2.0), 1e-15);
  EXPECT_EQ(shaders::imageRadius(0.5, true, glm::dvec2(0.0, 1.0), glm::dvec2(1.0, 0.0)), 0.5);
  EXPECT_EQ(shaders::imageRadius(0.5, false, glm::dvec2(1.0, 0.0), glm::dvec2(1.0, 0.0)), 0.5);
}

// An edge from (-1/2, 0) to (1/2, 0) at depth 2, normal +y, the map 4
// outside: the widest half-width r (1/2 - 1/4) = 1/8 at r = 1/2. A texel
// counts on its own side within it; past an end, the end is the nearest
// point; a nearer surface outside is no discontinuity.
TEST(SsocDistortion, TexelsKeepToTheirSideAndTheirWidth) {
  const shaders::SsocEdge<double> e{{-0.5, 0.0}, {0.5, 0.0}, 0.5, 0.5, {0.0, 1.0}};
  const auto far4 = [](const glm::dvec2&) { return 4.0; };
  double d = 0.0;
  Texel t = shaders::distortionTexel(e, glm::dvec2(0.0, 0.1), false, 0.5, false, 0.01, far4, d);
  EXPECT_TRUE(t.covered);
  EXPECT_EQ(t.q, glm::dvec2(0.0, 0.0));
  EXPECT_EQ(t.z_near, 2.0);
  EXPECT_EQ(t.z_far, 4.0);
  EXPECT_EQ(d, 0.1);
  EXPECT_FALSE(
      shaders::distortionTexel(e, glm::dvec2(0.0, 0.13), false, 0.5, false, 0.01, far4, d).covered);
  EXPECT_FALSE(
      shaders::distortionTexel(e, glm::dvec2(0.0, 0.1), true, 0.5, false, 0.01, far4, d).covered);
  EXPECT_TRUE(
      shaders::distortionTexel(e, glm::dvec2(0.0, -0.1), true, 0.5, false, 0.01, far4, d).covered);
  t = shaders::distortionTexel(e, glm::dvec2(0.6, 0.05), false, 0.5, false, 0.01, far4, d);
  EXPECT_TRUE(t.covered);
  EXPECT_EQ(t.q, glm::dvec2(0.5, 0.0));
  EXPECT_NEAR(d, std::sqrt(0.0125), 1e-16);
  const auto near = [](const glm::dvec2&) { return 1.5; };
  EXPECT_FALSE(
      shaders::distortionTexel(e, glm::dvec2(0.0, 0.1), false, 0.5, false, 0.01, near, d).covered);
}

TEST(SsocCases, PackingKeepsEveryFieldToItsLimit) {
  const shaders::SsocCases full{31, 31, 31, 31, 31, 31};
  const shaders::SsocCases back = shaders::SsocCases::unpack(full.pack());
  EXPECT_EQ(back.plain, 31u);
  EXPECT_EQ(back.limit, 31u);
  EXPECT_EQ(full.pack(), (1u << 30) - 1);
  EXPECT_EQ((shaders::SsocCases{0, 0, 0, 0, 0, 1}).pack(), 1u << 25);
  EXPECT_EQ(shaders::SsocCases::unpack(28u << 15).multiplied, 28u);  // 4 taps x 7 lookups
}

pipeline::Scene shipped(const std::string& name) {
  return pipeline::loadScene(testing_support::dataPath("scenes/" + name + ".json"));
}

// A visibility pass over a scene at 16 x 16, for passes run by hand.
struct HandPass {
  explicit HandPass(const pipeline::Scene& s)
      : scene(s),
        geometry(pipeline::buildSceneGeometry(s, 16, 16)),
        depth(16, 16, raster::DepthFormat::D24_UNORM_S8_UINT),
        v(16, 16, raster::ColorFormat::R32F),
        params(pipeline::resolveParams(pipeline::findTechnique("ssoc07")->info(), {}, {}, "test")),
        pass{scene, geometry, 0, device, framebuffer(), v, params, log, nullptr} {}
  raster::Framebuffer framebuffer() {
    raster::Framebuffer fb;
    fb.depth_stencil = &depth;
    return fb;
  }
  const pipeline::Scene& scene;
  pipeline::SceneGeometry geometry;
  raster::Device device{{.threads = 1}};
  raster::DepthStencilSurface depth;
  raster::ColorSurface v;
  pipeline::ParamValues params;
  pipeline::PassLog log;
  pipeline::VisibilityPass pass;
};

// z_far is the depth of whatever lies behind a silhouette: the plate's
// ground casts nothing, so the casters' map holds only the plate (its empty
// texels at the far plane), and the map of every object holds the ground,
// 4 below the light on the -Y face's axis. That depth also bounds the face's
// quads (faceFar).
TEST(Ssoc07, TheDepthBehindASilhouetteIsTheGroundsNotTheFarPlane) {
  const pipeline::Scene s = plateScene(0.3);
  HandPass h(s);
  pipeline::CubeShadowMapOptions o = pipeline::CubeShadowMapOptions::parse(h.params);
  o.size = 64;
  const glm::dvec3 light = s.lights[0].center;
  const pipeline::CubeShadowMaps casters = pipeline::renderCubeShadowMaps(h.pass, light, o);
  const pipeline::CubeShadowMaps every =
      pipeline::renderCubeShadowMaps(h.pass, light, o, nullptr, true);
  EXPECT_NEAR(pipeline::faceFar(casters, 3), casters.far, 1e-9 * casters.far);
  EXPECT_NEAR(pipeline::faceFar(every, 3), 4.0, 2e-3);
  EXPECT_LT(casters.faces[3]->depthAt(32, 32), every.faces[3]->depthAt(2, 2));  // plate, ground
  EXPECT_EQ(casters.faces[3]->depthAt(2, 2), 1.0f);
}

// Inside a face a lookup keeps to it, at texel floor((u / 2 + 1/2) size);
// past the face's edge it lands where the direction's own face has it, the
// same texel cubeMapPoint gives that direction's point.
TEST(SsocCube, LookupsPastAFaceEdgeLandInTheFaceTheirDirectionFallsIn) {
  const pipeline::Scene s = shipped("default");
  HandPass h(s);
  pipeline::CubeShadowMapOptions o = pipeline::CubeShadowMapOptions::parse(h.params);
  o.size = 64;
  const glm::dvec3 light = s.lights[0].center;
  const pipeline::CubeShadowMaps maps = pipeline::renderCubeShadowMaps(h.pass, light, o);
  const pipeline::SsocCubeD cube = pipeline::doubleCube(maps);
  const glm::dvec3 p = light + glm::dvec3(0.2, -1.0, 0.1);
  for (int f = 0; f < 6; ++f) {
    const shaders::SsocLocation<double> in = cube.locate(f, glm::dvec2(0.3, -0.2), p);
    EXPECT_EQ(in.face, f);
    EXPECT_EQ(in.i, 41);  // (0.15 + 0.5) x 64 = 41.6
    EXPECT_EQ(in.j, 38);  // (0.5 + 0.1) x 64 = 38.4
    for (const glm::dvec2 u : {glm::dvec2(1.5, 0.2), glm::dvec2(-0.3, -1.25)}) {
      const shaders::SsocLocation<double> out = cube.locate(f, u, p);
      const glm::dvec3 d = cube.fwd[f] + cube.right[f] * u.x + cube.up[f] * u.y;
      const shaders::CubeMapPoint<double> q =
          shaders::cubeMapPoint(maps.view_projections, 64, light, light + d);
      EXPECT_NE(out.face, f);
      EXPECT_EQ(out.face, q.face);
      EXPECT_EQ(out.i, static_cast<int>(std::floor(q.x)));
      EXPECT_EQ(out.j, static_cast<int>(std::floor(q.y)));
      // p as that face sees it.
      const shaders::CubeMapPoint<double> pf =
          shaders::cubeFacePoint(maps.view_projections, 64, out.face, p);
      EXPECT_EQ(out.p_z, pf.w);
    }
    // The directions are the face's: NDC (0, 0) is its axis.
    EXPECT_EQ(shaders::cubeFaceIndex(cube.fwd[f]), f);
  }
}

// With no light radius every distortion region is empty or distorts
// nothing, so V is the plain shadow-map test's: hard-sm's bytes.
TEST(Ssoc07, APointLightGivesHardSmsBytes) {
  pipeline::Scene s = shipped("default");
  s.lights[0].radius = 0.0;
  pipeline::RenderResult r;
  const std::vector<float> v =
      testing_support::renderTechniqueV(s, "ssoc07", {{"lookups", "nearest"}}, 96, &r);
  EXPECT_EQ(v, testing_support::renderTechniqueV(s, "hard-sm", {}, 96));
  EXPECT_GT(testing_support::techniqueCounter(r, "taps_plain"), 5000u);
}

// A square plate under the light, on the -Y face's axis: across the row
// through the plate's centre the penumbrae are where and as wide as the
// ray-traced ones (the light summed over the row within half a pixel's
// worth), off by no more than the paper's 3t^2 - 2t^3 against a disk's cap
// (about 0.065, darker inside, brighter outside).
TEST(Ssoc07, APlatesPenumbraOnTheFacesAxisIsTheReferencesWidth) {
  const pipeline::Scene s = plateScene(0.3);
  const int size = 128;
  const std::vector<float> v = testing_support::renderTechniqueV(s, "ssoc07", {}, size);
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, size, size, ro);
  int partial = 0;
  double sum = 0.0, sum_ref = 0.0, worst = 0.0;
  for (int x = 0; x < size; ++x) {
    const size_t i = static_cast<size_t>(size / 2) * size + x;
    partial += v[i] > 0.01f && v[i] < 0.99f;
    sum += v[i];
    sum_ref += ref.visibility[i];
    worst = std::max(worst, std::fabs(double(v[i]) - ref.visibility[i]));
  }
  EXPECT_GE(partial, 12);  // two penumbrae of about 7 pixels
  EXPECT_NEAR(sum, sum_ref, 0.5);
  EXPECT_LT(worst, 0.07);
}

// Every tap ends once: outside every region (plain), in a region already
// seen (same), still hidden, or at the chain's end; the middle cases only
// lead on. Four taps a receiver pixel (bilinear), one (nearest). A longer
// chain finds more penumbrae to multiply.
TEST(Ssoc07, EveryTapEndsInOneCaseAndTheChainFindsOverlaps) {
  const pipeline::Scene s = shipped("overlap");
  const int size = 96;
  for (const std::string lookups : {"bilinear", "nearest"}) {
    pipeline::RenderResult r;
    const std::vector<float> v =
        testing_support::renderTechniqueV(s, "ssoc07", {{"lookups", lookups}}, size, &r);
    const auto c = [&](const std::string& n) { return testing_support::techniqueCounter(r, n); };
    uint64_t receivers = 0;
    for (const pipeline::PassRecord& p : r.passes)
      if (p.name == "eye pass") receivers = p.counters.fragments_shaded;
    EXPECT_EQ(c("taps_plain") + c("chain_same_region") + c("chain_still_hidden") + c("chain_limit"),
              receivers * (lookups == "bilinear" ? 4 : 1));
    EXPECT_GT(c("chain_multiplied"), 0u);
    EXPECT_GT(c("chain_still_hidden"), 0u);
    EXPECT_GT(c("penumbra_pixels"), 500u);
    for (const float x : v) {
      ASSERT_GE(x, 0.0f);
      ASSERT_LE(x, 1.0f);
    }
  }
  pipeline::RenderResult one, three;
  testing_support::renderTechniqueV(s, "ssoc07", {{"chain", "1"}}, size, &one);
  testing_support::renderTechniqueV(s, "ssoc07", {{"chain", "7"}}, size, &three);
  EXPECT_GT(testing_support::techniqueCounter(one, "chain_limit"),
            testing_support::techniqueCounter(three, "chain_limit"));
  EXPECT_GT(testing_support::techniqueCounter(three, "chain_multiplied"),
            testing_support::techniqueCounter(one, "chain_multiplied"));
}

// The twin is the same algorithm: the same cases within a few taps in a
// thousand, V within the maps' rounding and the float points (receivers
// RMSE below 0.02 at 128^2); half-float maps round visibly more.
TEST(Ssoc07, TheTwinRunsTheSameChainInDouble) {
  const pipeline::Scene s = shipped("default");
  pipeline::RenderResult emulated, exact;
  const std::vector<float> ve = testing_support::renderTechniqueV(s, "ssoc07", {}, 128, &emulated);
  const std::vector<float> vx =
      testing_support::renderTechniqueV(s, "ssoc07", {{"arithmetic", "exact"}}, 128, &exact);
  const std::vector<float> vh =
      testing_support::renderTechniqueV(s, "ssoc07", {{"map_format", "rgba16f"}}, 128);
  for (const std::string n : {"penumbra_pixels", "chain_same_region", "chain_still_hidden"}) {
    const double a = testing_support::techniqueCounter(emulated, n);
    const double b = testing_support::techniqueCounter(exact, n);
    EXPECT_GT(a, 100.0) << n;
    EXPECT_NEAR(a, b, 0.01 * a) << n;
  }
  const std::vector<uint8_t> all(ve.size(), 1);
  const pipeline::VisibilityMetrics m = pipeline::compareVisibility(ve, vx, all);
  EXPECT_GT(m.receivers.differing, 0u);
  EXPECT_LT(m.receivers.rmse, 0.02);
  const pipeline::VisibilityMetrics h = pipeline::compareVisibility(vh, vx, all);
  EXPECT_GT(h.receivers.rmse, m.receivers.rmse);
  for (const float x : vx) {
    EXPECT_GE(x, 0.0f);
    EXPECT_LE(x, 1.0f);
  }
}

// The paper's failure cases (section 6), each on its scene: they render,
// the chain finds overlapping penumbrae there (case 3) and ends some taps
// still hidden, and every V, emulated and twin, is finite and in [0, 1]
// (no clamp follows the product: this is the value the pass computed).
TEST(Ssoc07, ThePapersFailureScenesStayFiniteAndInRange) {
  for (const std::string name : {"overlap", "fork", "stacked", "grille"}) {
    const pipeline::Scene s = shipped(name);
    for (const std::string arithmetic : {"emulated", "exact"}) {
      pipeline::RenderResult r;
      const std::vector<float> v =
          testing_support::renderTechniqueV(s, "ssoc07", {{"arithmetic", arithmetic}}, 64, &r);
      size_t partial = 0;
      for (const float x : v) {
        ASSERT_TRUE(std::isfinite(x)) << name;
        ASSERT_GE(x, 0.0f) << name;
        ASSERT_LE(x, 1.0f) << name;
        partial += x > 0.0f && x < 1.0f;
      }
      EXPECT_GT(partial, 20u) << name << " " << arithmetic;
      EXPECT_GT(testing_support::techniqueCounter(r, "chain_multiplied"), 0u) << name;
      EXPECT_GT(testing_support::techniqueCounter(r, "chain_still_hidden"), 0u) << name;
    }
  }
}

// A linearized window depth at GL's ends and between: near 1, far 3, so
// 2nf / (f + n - (2d - 1)(f - n)) is 6 / 6, 6 / 2 and 6 / 4.
TEST(SsocDistortion, WindowDepthsLinearizeToTheirViewDepths) {
  EXPECT_EQ(shaders::linearDepth(0.0, 1.0, 3.0), 1.0);
  EXPECT_EQ(shaders::linearDepth(1.0, 1.0, 3.0), 3.0);
  EXPECT_EQ(shaders::linearDepth(0.5, 1.0, 3.0), 1.5);
}

}  // namespace
