// Property tests (rapidcheck) over random small scenes — one to three boxes
// over a ground, a sphere light, a camera on a sphere around them — rendered
// at 32 x 32 through every technique, checking what must hold whatever the
// scene: V finite and in [0, 1] before any clamp; no caster, V = 1; every
// caster above the light (behind it for every receiver), V = 1; a light of
// radius 1e-6, each soft technique's V is hard-sv's but on boundary pixels;
// the same bytes for 1 and 2 threads and two tile sizes. The suite runs a
// few scenes a property (RC_PARAMS in tests/CMakeLists.txt); longer:
//   RC_PARAMS="max_success=500" build/tests/stress_tests
// A failure prints the shrunk scene; it goes below as a regression case.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>

#include "pipeline/io/buffer_images.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/stress/stability_curves.hpp"
#include "pipeline/stress/stress_run.hpp"

namespace {

using glm::dvec3;
using pipeline::Scene;

constexpr int kSize = 32;

// A random scene in whole hundredths, so that shrinking moves toward round
// numbers and the printed counterexample can be typed back in.
struct RandomScene {
  struct Box {
    int hx, hy, hz;  // half sizes
    int x, y, z;     // centre
  };
  std::vector<Box> boxes;
  int light_x, light_y, light_z, light_radius;
  int azimuth_degrees, elevation_degrees, distance;

  std::string describe() const {
    std::ostringstream s;
    s << "light (" << light_x << ", " << light_y << ", " << light_z << ") r " << light_radius
      << ", camera az " << azimuth_degrees << " el " << elevation_degrees << " d " << distance;
    for (const Box& b : boxes)
      s << ", box half (" << b.hx << ", " << b.hy << ", " << b.hz << ") at (" << b.x << ", " << b.y
        << ", " << b.z << ")";
    return s.str() + " (hundredths)";
  }
};

void showValue(const RandomScene& r, std::ostream& os) {
  os << r.describe();
}

rc::Gen<RandomScene> randomScene() {
  const auto box = rc::gen::build<RandomScene::Box>(
      rc::gen::set(&RandomScene::Box::hx, rc::gen::inRange(5, 41)),
      rc::gen::set(&RandomScene::Box::hy, rc::gen::inRange(2, 31)),
      rc::gen::set(&RandomScene::Box::hz, rc::gen::inRange(5, 41)),
      rc::gen::set(&RandomScene::Box::x, rc::gen::inRange(-80, 81)),
      rc::gen::set(&RandomScene::Box::y, rc::gen::inRange(40, 121)),
      rc::gen::set(&RandomScene::Box::z, rc::gen::inRange(-80, 81)));
  return rc::gen::build<RandomScene>(
      rc::gen::set(&RandomScene::boxes,
                   rc::gen::container<std::vector<RandomScene::Box>>(*rc::gen::inRange(1, 4), box)),
      rc::gen::set(&RandomScene::light_x, rc::gen::inRange(-150, 151)),
      rc::gen::set(&RandomScene::light_y, rc::gen::inRange(220, 401)),
      rc::gen::set(&RandomScene::light_z, rc::gen::inRange(-150, 151)),
      rc::gen::set(&RandomScene::light_radius, rc::gen::inRange(5, 51)),
      rc::gen::set(&RandomScene::azimuth_degrees, rc::gen::inRange(0, 360)),
      rc::gen::set(&RandomScene::elevation_degrees, rc::gen::inRange(20, 71)),
      rc::gen::set(&RandomScene::distance, rc::gen::inRange(300, 601)));
}

// The camera on its sphere: the direction from sine and cosine tables of
// whole degrees would do; libm's are fine here (a scene, not a result).
// casters_receive false: only the ground receives (V there is the projected
// shadow alone, no caster's own terminator).
Scene build(const RandomScene& r, bool casters = true, bool above_light = false,
            bool casters_receive = true) {
  const double h = 0.01;
  const dvec3 light(r.light_x * h, r.light_y * h, r.light_z * h);
  Scene s =
      pipeline::stressGround("random", pipeline::stressSphereLight(light, r.light_radius * h));
  s.width = s.height = kSize;
  const double az = r.azimuth_degrees * M_PI / 180.0, el = r.elevation_degrees * M_PI / 180.0;
  s.camera.eye = dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)) *
                     (r.distance * h) +
                 dvec3(0.0, 0.3, 0.0);
  for (size_t i = 0; i < r.boxes.size(); ++i) {
    const RandomScene::Box& b = r.boxes[i];
    dvec3 centre(b.x * h, b.y * h, b.z * h);
    // Above the light's top by a margin: no segment from a receiver below
    // the light to a point of the light can reach it.
    if (above_light) centre.y = light.y + r.light_radius * h + b.hy * h + 0.5;
    pipeline::addStressObject(
        s, "box" + std::to_string(i),
        pipeline::placedMesh(pipeline::makeBox(1, 1, 1), dvec3(b.hx, b.hy, b.hz) * h, centre),
        casters, !above_light && casters_receive);
  }
  return s;
}

// Every technique's default; the shadow maps 128 a face (32 x 32 frames).
std::vector<pipeline::StressConfig> configs() {
  std::vector<pipeline::StressConfig> out;
  for (const pipeline::StressConfig& c : pipeline::stressConfigs(true)) {
    pipeline::StressConfig small = c;
    for (const char* id : {"hard-sm", "pcf", "flood04", "ssoc07"})
      if (c.technique == id) small.set["map_size"] = "128";
    out.push_back(small);
  }
  return out;
}

pipeline::RenderResult renderWith(const Scene& s, const pipeline::StressConfig& c, int threads = 1,
                                  int tile_size = 0) {
  pipeline::RenderOptions o;
  o.technique = c.technique;
  o.overrides = c.set;
  o.threads = threads;
  o.tile_size = tile_size;
  return pipeline::render(s, o);
}

std::vector<float> visibility(const pipeline::RenderResult& r) {
  return pipeline::surfaceValues(*r.visibility.at(0)).pixels;
}

RC_GTEST_PROP(StressInvariants, VIsFiniteAndInRangeBeforeAnyClamp, ()) {
  const Scene s = build(*randomScene());
  for (const pipeline::StressConfig& c : configs()) {
    const pipeline::UnclampedCounts u = pipeline::unclampedCounts(c, renderWith(s, c));
    RC_ASSERT(u.not_finite == 0u);
    if (u.check == pipeline::RangeCheck::Buffer) {
      RC_ASSERT(u.below_zero == 0u);
      RC_ASSERT(u.above_one == 0u);
    }
  }
}

// The pixels of V that are not 1 (0 when V = 1 everywhere), logged with the
// smallest value.
size_t notOne(const std::vector<float>& v) {
  size_t n = 0;
  float least = 1.0f;
  for (float x : v) {
    n += x != 1.0f ? 1 : 0;
    least = std::min(least, x);
  }
  if (n > 0) RC_LOG() << n << " pixels of V below 1, the least " << least << "\n";
  return n;
}

RC_GTEST_PROP(StressInvariants, NoCasterMeansVIsOneEverywhere, ()) {
  const Scene s = build(*randomScene(), false);
  for (const pipeline::StressConfig& c : configs()) {
    RC_LOG() << c.label() << "\n";
    RC_ASSERT(notOne(visibility(renderWith(s, c))) == 0u);
  }
}

// The receivers' pixels: the reference's mask (a technique may write V on
// a caster that does not receive: hard-sv's stencil covers the screen).
std::vector<uint8_t> receivers(const Scene& s) {
  pipeline::ReferenceOptions ro;
  ro.samples = 1;
  ro.jitter = false;
  ro.threads = 1;
  return pipeline::computeReference(s, 0, kSize, kSize, ro).receiver;
}

// Every caster above the light's top, receiving nothing: on the receivers
// V = 1. Left out: wedge02, whose LI starts at k, the paper's assumption
// that the eye is lit, so an eye above the casters, inside their umbra,
// breaks it (seed 11: 818 pixels at V = 0; docs/stress.md, W1).
RC_GTEST_PROP(StressInvariants, CastersAboveTheLightShadowNothing, ()) {
  const Scene s = build(*randomScene(), true, true);
  const std::vector<uint8_t> mask = receivers(s);
  for (const pipeline::StressConfig& c : configs()) {
    if (c.technique == "wedge02") continue;
    RC_LOG() << c.label() << "\n";
    std::vector<float> v = visibility(renderWith(s, c));
    for (size_t i = 0; i < v.size(); ++i)
      if (mask[i] == 0) v[i] = 1.0f;
    RC_ASSERT(notOne(v) == 0u);
  }
}

// Pixels whose 3 x 3 neighbourhood in V holds both a lit and a shadowed
// pixel (a pixel with no surface is lit: V's clear).
std::vector<uint8_t> boundary(const std::vector<float>& hard) {
  std::vector<uint8_t> b(hard.size(), 0);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      bool lit = false, dark = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int i = std::clamp(y + dy, 0, kSize - 1) * kSize + std::clamp(x + dx, 0, kSize - 1);
          lit = lit || hard[i] == 1.0f;
          dark = dark || hard[i] == 0.0f;
        }
      b[y * kSize + x] = lit && dark ? 1 : 0;
    }
  return b;
}

// On the ground's pixels (the casters receive nothing here: a caster's own
// terminator is each technique's approximation). The hard shadow of the
// volume and wedge techniques is hard-sv's; of those built on shadow maps
// (flood04, ssoc07) it is hard-sm's at the same map size. A boundary pixel
// is one by the hard V or by the technique's: a shadow narrower than a
// pixel may cover no pixel centre in the snapped volumes and one in a
// twin's double, so a lone pixel apart is allowed; a wrong region is not.
// ssoc07 runs `lookups=nearest`: its default four taps filtered bilinearly
// blur any boundary over a map texel (V = 0.56 to 0.98 beside it, its twin
// alike: the paper's prototype filter, not an error of the point light).
RC_GTEST_PROP(StressInvariants, APointLikeLightGivesTheHardShadowButOnBoundaries, ()) {
  Scene s = build(*randomScene(), true, false, false);
  s.lights[0].radius = 1e-6;
  const std::vector<uint8_t> ground = receivers(s);
  const std::vector<float> volumes = visibility(renderWith(s, {"hard-sv", {}}));
  const std::vector<float> maps = visibility(renderWith(s, {"hard-sm", {{"map_size", "128"}}}));
  for (const char* id : {"wedge02", "ssv03", "dcs08", "flood04", "ssoc07"}) {
    const bool on_maps = std::string(id) == "flood04" || std::string(id) == "ssoc07";
    const std::vector<float>& hard = on_maps ? maps : volumes;
    const std::vector<uint8_t> edge = boundary(hard);
    for (const char* arithmetic : {"emulated", "exact"}) {
      pipeline::StressConfig c{id, {{"arithmetic", arithmetic}}};
      if (on_maps) c.set["map_size"] = "128";
      if (std::string(id) == "ssoc07") c.set["lookups"] = "nearest";
      const std::vector<float> v = visibility(renderWith(s, c));
      const std::vector<uint8_t> own_edge = boundary(v);
      size_t off = 0;
      for (size_t i = 0; i < v.size(); ++i)
        if (ground[i] != 0 && edge[i] == 0 && own_edge[i] == 0 &&
            std::abs(v[i] - hard[i]) > 1.0f / 64) {
          ++off;
          RC_LOG() << "(" << i % kSize << ", " << i / kSize << "): " << v[i] << " against "
                   << hard[i] << "\n";
        }
      RC_LOG() << c.label() << ": " << off << " pixels off the hard shadow\n";
      RC_ASSERT(off == 0u);
    }
  }
}

RC_GTEST_PROP(StressInvariants, ThreadsAndTileSizesGiveTheSameBytes, ()) {
  const Scene s = build(*randomScene());
  for (const pipeline::StressConfig& c : configs()) {
    const pipeline::RenderResult a = renderWith(s, c, 1, 0);
    const pipeline::RenderResult b = renderWith(s, c, 2, 16);
    RC_LOG() << c.label();
    RC_ASSERT(pipeline::surfaceBytes(*a.lit).pixels == pipeline::surfaceBytes(*b.lit).pixels);
    RC_ASSERT(visibility(a) == visibility(b));
  }
}

}  // namespace

namespace {

// What each case's intent says it holds, held.
TEST(StressCases, EachCaseHoldsWhatItsIntentSays) {
  const auto caster = [](const pipeline::Scene& s, size_t i) -> const pipeline::SceneObject& {
    return s.objects.at(i);
  };
  const pipeline::Scene edge = pipeline::makeStressCase("edge_toward_light").scene;
  // The wall's edge x = 0.5, z = 0.02 runs along y through the light's centre.
  EXPECT_EQ(edge.lights[0].center.x, 0.5);
  EXPECT_EQ(edge.lights[0].center.z, 0.02);
  const pipeline::Scene touching = pipeline::makeStressCase("light_touching_receiver").scene;
  EXPECT_EQ(touching.lights[0].center.y, touching.lights[0].radius);
  EXPECT_EQ(caster(pipeline::makeStressCase("open_mesh").scene, 1).topology.boundary_edges, 4u);
  const pipeline::MeshTopology fin =
      caster(pipeline::makeStressCase("nonmanifold_fin").scene, 1).topology;
  EXPECT_EQ(fin.nonmanifold_edges, 1u);
  EXPECT_GT(fin.boundary_edges, 0u);
  const pipeline::Scene slivers = pipeline::makeStressCase("slivers_and_zero_area").scene;
  // Two with coincident corners (topology's count); the collinear one is not.
  EXPECT_EQ(caster(slivers, 2).topology.degenerate_triangles, 2u);
  const pipeline::Scene teapot_scene = pipeline::makeStressCase("teapot_unwelded").scene;
  const pipeline::SceneObject& teapot = caster(teapot_scene, 1);
  EXPECT_EQ(teapot.mesh.positions.size(), 3 * teapot.mesh.triangles.size());
  EXPECT_GT(teapot.topology.boundary_edges, 0u);
  EXPECT_EQ(pipeline::makeStressCase("casters_64").scene.objects.size(), 65u);
  EXPECT_EQ(pipeline::makeStressCase("casters_256").scene.objects.size(), 257u);
  EXPECT_EQ(pipeline::makeStressCase("tiny_light").scene.lights[0].radius, 1e-6);
  const pipeline::Scene far = pipeline::makeStressCase("translated_1e5").scene;
  EXPECT_DOUBLE_EQ(
      glm::length(far.lights[0].center - pipeline::makeStressCase("plate").scene.lights[0].center),
      1e5);
  EXPECT_GE(pipeline::makeStressCase("million_triangles").scene.triangleCount(), 1000000u);
  EXPECT_THROW(pipeline::makeStressCase("plates"), pipeline::InputError);
}

// The stress suite's first bug: accum's shadow-map samples were added
// twice where two faces of the 0.05-degree prism tie in D24 depth (V = 2
// at one pixel of slivers_and_zero_area at 128 x 128).
TEST(StressCases, AccumAddsEachShadowMapSampleOncePerPixel) {
  const pipeline::StressCase c = pipeline::makeStressCase("slivers_and_zero_area");
  const pipeline::StressConfig config{"accum", {{"method", "sm"}}};
  pipeline::RenderOptions o;
  o.technique = config.technique;
  o.overrides = config.set;
  o.width = o.height = 128;
  const pipeline::UnclampedCounts u =
      pipeline::unclampedCounts(config, pipeline::render(c.scene, o));
  EXPECT_EQ(u.check, pipeline::RangeCheck::Buffer);
  EXPECT_EQ(u.above_one, 0u);
  EXPECT_LE(u.v_max, 1.0f);
}

}  // namespace

namespace {

pipeline::CurvePoint point(const char* axis, double value, double rmse, bool finished = true) {
  pipeline::CurvePoint p;
  p.axis = axis;
  p.value = value;
  p.config = "c";
  p.finished = finished;
  p.receivers.rmse = rmse;
  return p;
}

// The floor at the base is e = 0.02, the limit max(0.04, 0.03) = 0.04.
TEST(StabilityCurves, LeavingTheFloorIsTheFirstPointPastTwiceTheBaseWalkingOut) {
  const std::vector<pipeline::CurvePoint> points = {
      point("scale", 1e-3, 0.5),   point("scale", 1e-2, 0.041), point("scale", 1e-1, 0.04),
      point("scale", 1.0, 0.02),   point("scale", 10.0, 0.03),  point("scale", 100.0, 0.039),
      point("offset", 0.0, 0.02),  point("offset", 10.0, 0.02), point("offset", 100.0, 0.0, false),
      point("offset", 1000.0, 0.9)};
  EXPECT_EQ(pipeline::leavesFloorAt(points, "c", "scale", false), 1e-2);  // 0.04 is not past
  EXPECT_TRUE(std::isnan(pipeline::leavesFloorAt(points, "c", "scale", true)));
  EXPECT_EQ(pipeline::leavesFloorAt(points, "c", "offset", true), 100.0);  // did not finish
  EXPECT_TRUE(std::isnan(pipeline::leavesFloorAt(points, "d", "offset", true)));
  // The floor's own scale: e + 0.01 when 2 e is less (e = 0.002: 0.012).
  const std::vector<pipeline::CurvePoint> small = {
      point("offset", 0.0, 0.002), point("offset", 10.0, 0.0119), point("offset", 100.0, 0.0121)};
  EXPECT_EQ(pipeline::leavesFloorAt(small, "c", "offset", true), 100.0);
}

TEST(StabilityCurves, TheTransformMovesEverythingAndScalesTheMapsNearPlane) {
  const pipeline::Scene base = pipeline::makeStressCase("plate").scene;
  const pipeline::Scene s = pipeline::transformedScene(base, 1e3, {1.0, 2.0, 3.0});
  EXPECT_EQ(s.camera.eye, base.camera.eye * 1e3 + glm::dvec3(1.0, 2.0, 3.0));
  EXPECT_EQ(s.camera.near, base.camera.near * 1e3);
  EXPECT_EQ(s.lights[0].radius, base.lights[0].radius * 1e3);
  EXPECT_EQ(s.objects[1].mesh.positions[0],
            glm::vec3(glm::dvec3(base.objects[1].mesh.positions[0]) * 1e3 + glm::dvec3(1, 2, 3)));
  EXPECT_DOUBLE_EQ(s.parameters.at("hard-sm").at("near").get<double>(), 0.02 * 1e3);
}

}  // namespace
namespace {

// The property's seed 7, shrunk: a box above the light's top, the eye below
// it. The twin's eye ray, a whole line, met the box's upward wedges behind
// the eye and darkened a ground pixel (V = 0.9996, LI above k at 64 pixels);
// a wedge counts only where the ray's stretch inside it lies ahead of the
// eye, as on the GPU, which never draws one behind it.
TEST(StressCases, Wedge02TwinCountsNoWedgeBehindTheEye) {
  RandomScene r;
  r.light_x = -150;
  r.light_y = 220;
  r.light_z = -150;
  r.light_radius = 41;
  r.azimuth_degrees = 0;
  r.elevation_degrees = 27;
  r.distance = 300;
  r.boxes = {{5, 2, 5, -80, 40, -80}};
  const Scene s = build(r, true, true);
  ASSERT_LT(s.camera.eye.y, s.objects[1].mesh.positions[0].y);  // the eye below the box
  for (const char* arithmetic : {"emulated", "exact"}) {
    const pipeline::RenderResult res = renderWith(s, {"wedge02", {{"arithmetic", arithmetic}}});
    const std::vector<float> v = visibility(res);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](float x) { return x == 1.0f; })) << arithmetic;
    EXPECT_EQ(pipeline::unclampedCounts({"wedge02", {{"arithmetic", arithmetic}}}, res).above_one,
              0u)
        << arithmetic;
  }
}

}  // namespace
namespace {

// The same tie through ssv03's split rect light: each part's V was added
// over the receivers with depth EQUAL, so twice where the prism's faces tie
// (V = 2 with this light); the parts are now summed by a full-screen pass,
// once a pixel.
TEST(StressCases, Ssv03SumsEachSplitPartOncePerPixel) {
  pipeline::StressCase c = pipeline::makeStressCase("slivers_and_zero_area");
  pipeline::Light& l = c.scene.lights[0];
  l.type = pipeline::LightType::Rect;
  l.center = {0.5, 3.0, 1.0};
  l.half_u = {0.3, 0.0, 0.0};
  l.half_v = {0.0, 0.0, 0.3};
  const pipeline::StressConfig config{"ssv03", {{"split", "2"}}};
  pipeline::RenderOptions o;
  o.technique = config.technique;
  o.overrides = config.set;
  o.width = o.height = 128;
  EXPECT_LE(pipeline::unclampedCounts(config, pipeline::render(c.scene, o)).v_max, 1.0f);
}

}  // namespace
