// dcs08 (depth-complexity sampling): with the reference fed exactly the
// samples dcs08 counts at each pixel, the two agree on the count of visible
// samples; the twin agrees with the emulation wherever no packing or table
// intervenes; bad layouts are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <map>
#include <sstream>
#include <string>

#include "pipeline/geometry/sample_pattern.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/geometry/volume_counts.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/reference/surface_points.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/dcs08/counter_layout.hpp"
#include "pipeline/techniques/dcs08/dcs_tables.hpp"
#include "pipeline/techniques/dcs08/opacity_units.hpp"
#include "shaders_cpp/dcs08/depth_complexity.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using Settings = std::map<std::string, std::string>;

pipeline::Scene shipped(const std::string& name) {
  return pipeline::loadScene(testing_support::dataPath("scenes/" + name + ".json"));
}

// The smallest sine of the angle between a sample's ray and the pixel's own triangle.
double grazing(const pipeline::Scene& s, const pipeline::SurfacePoints& sp,
               const pipeline::SamplePattern& pattern, size_t i, int size) {
  const pipeline::TriangleMesh& m = s.objects[static_cast<size_t>(sp.object[i])].mesh;
  const auto& t = m.triangles[static_cast<size_t>(sp.triangle[i])];
  const glm::dvec3 a(m.positions[t[0]]), b(m.positions[t[1]]), c(m.positions[t[2]]);
  const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  double least = 1.0;
  for (int k = 0; k < pattern.size(); ++k) {
    const glm::dvec3 q = pipeline::patternWorldPoint(
        s.lights[0], sp.position[i],
        pattern.pointAt(k, static_cast<int>(i % size), static_cast<int>(i / size)));
    least = std::min(least, std::fabs(glm::dot(n, glm::normalize(q - sp.position[i]))));
  }
  return least;
}

// The closest distance between segments p0 -> p1 and q0 -> q1 (double).
double segmentDistance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                       const glm::dvec3& q1) {
  const glm::dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  const double c = glm::dot(d1, r), b = glm::dot(d1, d2), denom = a * e - b * b;
  double s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0 || t > 1.0) {
    t = std::clamp(t, 0.0, 1.0);
    s = std::clamp((b * t - c) / a, 0.0, 1.0);
  }
  return glm::length((p0 + s * d1) - (q0 + t * d2));
}

// The smallest angle (radians, as distance over reach) by which a sample's
// ray from the reference's point passes a caster edge that is a silhouette
// from that point: where it is tiny, the rasterized point the reference
// traces from and dcs08's (the exact hit, lifted) see the sample on
// different sides of the edge.
double nearestSilhouettePass(const pipeline::Scene& s, const pipeline::SurfacePoints& sp,
                             const pipeline::SamplePattern& pattern, size_t i, int size) {
  const glm::dvec3 p = sp.position[i];
  double least = 1.0;
  for (const pipeline::SceneObject& o : s.objects) {
    if (!o.casts) continue;
    const pipeline::EdgeAdjacency adj = pipeline::buildEdgeAdjacency(o.mesh);
    for (const pipeline::SilhouetteEdge& e :
         pipeline::silhouetteEdges(adj, pipeline::trianglesFacing(o.mesh, p))) {
      const glm::dvec3 a(o.mesh.positions[e.from]), b(o.mesh.positions[e.to]);
      const double reach = std::min(glm::length(a - p), glm::length(b - p));
      for (int k = 0; k < pattern.size(); ++k) {
        const glm::dvec3 q = pipeline::patternWorldPoint(
            s.lights[0], p,
            pattern.pointAt(k, static_cast<int>(i % size), static_cast<int>(i / size)));
        least = std::min(least, segmentDistance(p, q, a, b) / reach);
      }
    }
  }
  return least;
}

// dcs08's pattern at its defaults (seed 1, a 16 x 16 decorrelation tile,
// exact-float positions) and the Embree reference tracing exactly it.
pipeline::SamplePattern defaultPattern(const pipeline::Scene& s, int samples) {
  return pipeline::samplePattern(s.lights[0].type, samples, 1, false, 16);
}
pipeline::Reference samePatternReference(const pipeline::Scene& s, int samples, int size) {
  const pipeline::SamplePattern pattern = defaultPattern(s, samples);
  pipeline::ReferenceOptions ro;
  ro.pattern = &pattern;
  ro.threads = 2;
  return pipeline::computeReference(s, 0, size, size, ro);
}

struct SameSampleResult {
  size_t receivers = 0, differing = 0, unexplained = 0;
  std::string listing;  // one line per differing pixel, with its reason
};

// Why a pixel's count differs from the ray tracer's: the twin (the same
// algorithm in double) agrees with Embree, so float32 decided it (a volume
// side or wedge face within rounding of the lifted point); or a sample's
// ray grazes the pixel's own triangle, where the lifted point and the ray's
// offset start see different sides; or (on every scene, not only where it
// was first seen) a sample's ray passes within 1e-4 rad of a silhouette
// edge, where the reference's rasterized point and the twin's exact one
// (up to ~3e-5 apart on the ground) see the sample on different sides.
const char* reason(long twin, long embree, double min_sin, double silhouette_pass) {
  if (twin == embree) return "float32 (the double twin agrees with Embree)";
  if (min_sin < 0.02) return "a sample grazing the pixel's own triangle";
  if (silhouette_pass < 1e-4)
    return "a sample's ray within 1e-4 rad of a silhouette edge (the reference's rasterized "
           "point and the exact one differ)";
  return nullptr;
}

// dcs08 with exact-float positions and per-sample tests against Embree
// tracing the same per-pixel points; counts in units of 1 / levels of a
// sample (levels: the scene's opacity units, 1 where every caster is opaque).
SameSampleResult sameSamples(const pipeline::Scene& s, const std::string& name, int size,
                             int samples, int levels) {
  const Settings set = {
      {"positions", "float"}, {"coverage", "naive"}, {"samples", std::to_string(samples)}};
  const std::vector<float> v = testing_support::renderTechniqueV(s, "dcs08", set, size);
  const pipeline::Reference ref = samePatternReference(s, samples, size);
  const pipeline::SamplePattern pattern = defaultPattern(s, samples);
  const std::vector<float> twin = testing_support::renderTechniqueV(
      s, "dcs08", {{"arithmetic", "exact"}, {"samples", std::to_string(samples)}}, size);
  const pipeline::SurfacePoints sp = pipeline::surfacePoints(s, size, size, 2);
  SameSampleResult r;
  std::ostringstream out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!ref.receiver[i]) continue;
    ++r.receivers;
    const long ours = std::lround(v[i] * samples * levels),
               theirs = std::lround(ref.visibility[i] * samples * levels);
    if (ours == theirs) continue;
    ++r.differing;
    const long twin_count = std::lround(twin[i] * samples * levels);
    const double min_sin = grazing(s, sp, pattern, i, size);
    const double pass = nearestSilhouettePass(s, sp, pattern, i, size);
    const char* why = reason(twin_count, theirs, min_sin, pass);
    r.unexplained += why == nullptr;
    out << "  " << name << " pixel (" << i % size << ", " << i / size << ") on "
        << s.objects[static_cast<size_t>(sp.object[i])].name << ": dcs08 sees " << ours << " of "
        << samples * levels << ", Embree " << theirs << ", the twin " << twin_count
        << "; smallest sine to "
        << "its triangle " << min_sin << ", nearest pass by a silhouette " << pass << ": "
        << (why != nullptr ? why : "UNEXPLAINED") << "\n";
  }
  r.listing = out.str();
  return r;
}

// The same-sample bound at 128², N = 16: at most 1 pixel in 1,000 differs,
// each with its reason, the differing pixels printed.
void expectSameSamples(const pipeline::Scene& s, const std::string& name, int levels = 1) {
  const SameSampleResult r = sameSamples(s, name, 128, 16, levels);
  EXPECT_GT(r.receivers, 6000u) << name;
  EXPECT_LE(r.differing * 1000, r.receivers) << r.differing << " of " << r.receivers << "\n"
                                             << r.listing;
  EXPECT_EQ(r.unexplained, 0u) << r.listing;
  std::printf("%s: %zu of %zu receiver pixels differ\n%s", name.c_str(), r.differing, r.receivers,
              r.listing.c_str());
}

TEST(Dcs08SameSamples, CountsTheVisibleSamplesTheRayTracerFinds) {
  for (const char* name : {"default", "cylinder", "teapots"})
    expectSameSamples(shipped(name), name);
}

// A planar disk light turned 28 degrees off facing down: the pattern in the
// unit disk on the light's own fixed frame (a rect's code path with a
// disk's points), against the reference tracing the same world points.
TEST(Dcs08SameSamples, CountsTheSamplesOfATiltedDiskLight) {
  expectSameSamples(shipped("disk"), "disk");
}

// Semi-opaque casters of opacity 0.5, 0.75 and 0.25, whole units of dcs08's
// default 4 levels: each sample's 1 - Sat(D) in quarters equals the
// reference's transmittance past the same casters (which sums the exact
// opacities along each ray), and some pixels see fractions no opaque
// scene has: a quarter or three quarters of a sample.
TEST(Dcs08SameSamples, SumsTheOpacityOfSemiOpaqueCastersAsTheRayTracerDoes) {
  expectSameSamples(shipped("translucent"), "translucent", 4);
  // A non-convex semi-opaque caster: the bunny at 0.25 (one unit of 4),
  // where rays pass it twice (an ear and the head).
  pipeline::Scene bunny = shipped("default");
  bunny.objects[0].opacity = 0.25;
  expectSameSamples(bunny, "default with the bunny at opacity 0.25", 4);
  const pipeline::Scene s = shipped("translucent");
  const std::vector<float> v = testing_support::renderTechniqueV(
      s, "dcs08", {{"positions", "float"}, {"coverage", "naive"}, {"samples", "16"}}, 128);
  size_t odd_quarters = 0;  // V x 64 odd: some sample seen 1/4 or 3/4 of the way
  for (const float x : v)
    odd_quarters += std::lround(x * 64.0f) % 2 != 0;
  EXPECT_GT(odd_quarters, 100u);
}

// A textured rect light: each sample weighted by the emission under its
// pixel's point, as the reference weighs the same points.
TEST(Dcs08SameSamples, WeighATexturedLightsSamplesAsTheRayTracerDoes) {
  const pipeline::Scene s = shipped("textured");
  const int size = 96, samples = 64;
  pipeline::RenderResult r;
  const std::vector<float> v = testing_support::renderTechniqueV(
      s, "dcs08", {{"positions", "float"}, {"coverage", "naive"}}, size, &r);
  EXPECT_EQ(testing_support::techniqueCounter(r, "pixels_with_no_emitting_sample"), 0u);
  const pipeline::Reference ref = samePatternReference(s, samples, size);
  size_t receivers = 0, differ = 0, penumbra = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!ref.receiver[i]) continue;
    ++receivers;
    penumbra += ref.visibility[i] > 0.0f && ref.visibility[i] < 1.0f;
    differ += std::fabs(v[i] - ref.visibility[i]) > 1e-5f;
  }
  EXPECT_GT(penumbra, 200u);  // the weights matter somewhere
  EXPECT_LE(differ * 1000, 2 * receivers) << differ << " of " << receivers;
  std::printf("textured: %zu of %zu receiver pixels differ by more than 1e-5 (%zu in penumbra)\n",
              differ, receivers, penumbra);
}

// The edge LUT depends only on the pattern and its sizes: a second frame
// with the same pattern reuses it (counted) and renders the bits a freshly
// built table gives; a new seed builds a new one.
TEST(Dcs08Lut, ASecondFrameReusesTheTablesAndRendersTheSameBits) {
  const pipeline::Scene s = shipped("overlap");
  pipeline::RenderResult first, second, other, fresh;
  const Settings set = {{"seed", "12345"}};
  pipeline::clearEdgeLutCache();
  testing_support::renderTechniqueV(s, "dcs08", set, 64, &first);
  const std::vector<float> reused = testing_support::renderTechniqueV(s, "dcs08", set, 64, &second);
  testing_support::renderTechniqueV(s, "dcs08", {{"seed", "12346"}}, 64, &other);
  pipeline::clearEdgeLutCache();
  const std::vector<float> built = testing_support::renderTechniqueV(s, "dcs08", set, 64, &fresh);
  EXPECT_EQ(testing_support::techniqueCounter(first, "edge_lut_reused"), 0u);
  EXPECT_EQ(testing_support::techniqueCounter(second, "edge_lut_reused"), 1u);
  EXPECT_EQ(testing_support::techniqueCounter(other, "edge_lut_reused"), 0u);
  EXPECT_EQ(testing_support::techniqueCounter(fresh, "edge_lut_reused"), 0u);
  EXPECT_EQ(reused, built);
}

// A light whose only emitting texel is one of 16 x 16, sampled 64 times a
// pixel: where none of a pixel's points lies on it, dcs08, its twin and the
// reference all give V = 1 (dcs08 counts those pixels), and elsewhere the
// three weigh the same points.
TEST(Dcs08SameSamples, APixelWhosePointsMissEveryEmittingTexelIsLit) {
  const std::string dir = testing_support::scratchDir();
  pipeline::Image8 image{16, 16, 1, std::vector<uint8_t>(256, 0)};
  image.pixels[5 * 16 + 11] = 255;
  pipeline::writePng(dir + "/one_texel.png", image);
  std::string text = testing_support::readText(testing_support::dataPath("scenes/textured.json"));
  const std::string from = "\"emission\": \"textured_emission.png\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"emission\": \"" + dir + "/one_texel.png\"");
  const pipeline::Scene s =
      pipeline::parseScene(text, "one_texel", testing_support::dataPath("scenes"));
  const int size = 48, samples = 64;
  pipeline::RenderResult r;
  const Settings set = {{"positions", "float"}, {"coverage", "naive"}, {"samples", "64"}};
  const std::vector<float> v = testing_support::renderTechniqueV(s, "dcs08", set, size, &r);
  const std::vector<float> twin = testing_support::renderTechniqueV(
      s, "dcs08", {{"arithmetic", "exact"}, {"samples", "64"}}, size);
  const pipeline::Reference ref = samePatternReference(s, samples, size);
  const uint64_t dark = testing_support::techniqueCounter(r, "pixels_with_no_emitting_sample");
  EXPECT_GT(dark, 0u);
  size_t receivers = 0, differ = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!ref.receiver[i]) continue;
    ++receivers;
    differ += std::fabs(v[i] - ref.visibility[i]) > 1e-5f || std::fabs(twin[i] - v[i]) > 1e-5f;
  }
  EXPECT_GT(receivers, dark);
  EXPECT_LE(differ * 100, receivers) << differ << " of " << receivers;
}

// The per-sample factors of pixel i in double, independently of dcs08's
// code: every pattern point traced against the casters' triangles
// (segmentCrossesTriangle), seen 1 - min(sum of opacity x passes, 1) of the
// way, lighting the reference's point with the ground's normal (0, 1, 0).
glm::dvec2 groundFactors(const pipeline::Scene& s, const pipeline::SurfacePoints& sp,
                         const pipeline::SamplePattern& pattern, int x, int y, int size) {
  const glm::dvec3 p = sp.position[static_cast<size_t>(y) * size + x];
  const glm::dvec3 n(0.0, 1.0, 0.0), e = glm::normalize(s.camera.eye - p);
  const int shininess = s.objects.back().material.shininess;
  glm::dvec2 out(0.0);
  for (int k = 0; k < pattern.size(); ++k) {
    const glm::dvec3 q = pipeline::patternWorldPoint(s.lights[0], p, pattern.pointAt(k, x, y));
    double opacity = 0.0;
    for (const pipeline::SceneObject& o : s.objects) {
      if (!o.casts) continue;
      int entries = 0, exits = 0;
      for (const auto& t : o.mesh.triangles) {
        const glm::dvec3 a(o.mesh.positions[t[0]]), b(o.mesh.positions[t[1]]),
            c(o.mesh.positions[t[2]]);
        if (pipeline::segmentCrossesTriangle(p, q - p, a, b, c))
          (glm::dot(glm::cross(b - a, c - a), q - p) < 0.0 ? entries : exits) += 1;
      }
      opacity += o.opacity * std::max(entries, exits);
    }
    const double seen = std::max(0.0, 1.0 - opacity) / pattern.size();
    const glm::dvec3 l = glm::normalize(q - p);
    if (!(glm::dot(n, l) > 0.0)) continue;
    out.x += seen * glm::dot(n, l);
    out.y += seen * std::pow(std::max(glm::dot(n, glm::normalize(l + e)), 0.0), shininess);
  }
  return out;
}

// Per-sample lighting: the same counters give the same V bit for bit; on
// ground pixels the diffuse and specular factors are those computed
// independently in double (groundFactors) over the very points the
// reference traces, on every third ground pixel of the shadowed region and
// the open ground around it, with the sphere light (its disk turned to each
// point), the tilted disk light (the planar frame) and semi-opaque casters
// (samples partly seen); the twin's factors match the emulation's wherever
// the two count the same samples.
TEST(Dcs08Lighting, PerSampleLightsEachSampleAndKeepsV) {
  const int size = 64, samples = 16;
  for (const char* name : {"default", "disk", "translucent"}) {
    const pipeline::Scene s = shipped(name);
    const Settings base = {{"positions", "float"}, {"samples", std::to_string(samples)}};
    Settings per_sample = base;
    per_sample["lighting"] = "per_sample";
    pipeline::RenderResult r, twin;
    const std::vector<float> v =
        testing_support::renderTechniqueV(s, "dcs08", per_sample, size, &r);
    EXPECT_EQ(v, testing_support::renderTechniqueV(s, "dcs08", base, size)) << name;
    ASSERT_TRUE(r.direct.at(0));
    Settings exact = per_sample;
    exact["arithmetic"] = "exact";
    const std::vector<float> tv = testing_support::renderTechniqueV(s, "dcs08", exact, size, &twin);
    ASSERT_TRUE(twin.direct.at(0));
    const pipeline::SamplePattern pattern = defaultPattern(s, samples);
    const pipeline::SurfacePoints sp = pipeline::surfacePoints(s, size, size, 2);
    size_t checked = 0, off = 0, partial = 0, compared = 0;
    double worst_twin = 0.0;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const size_t i = static_cast<size_t>(y) * size + x;
        if (sp.object[i] < 0) continue;
        const glm::vec4 d = r.direct[0]->texel(x, y);
        if (v[i] == tv[i] && s.objects[static_cast<size_t>(sp.object[i])].name == "ground") {
          ++compared;
          const glm::vec4 t = twin.direct[0]->texel(x, y);
          worst_twin =
              std::max({worst_twin, std::fabs(double(d.x) - t.x), std::fabs(double(d.y) - t.y)});
        }
        if (i % 3 != 0 || s.objects[static_cast<size_t>(sp.object[i])].name != "ground") continue;
        const glm::dvec2 expected = groundFactors(s, sp, pattern, x, y, size);
        ++checked;
        partial += v[i] > 0.0f && v[i] < 1.0f;
        // The reference's point (a D24 depth unprojected) and the shading's
        // (interpolated) differ most near the horizon: 2e-5 of N.L there. A
        // sample decided differently moves a factor by up to 1/16.
        off += std::fabs(d.x - expected.x) > 1e-4 || std::fabs(d.y - expected.y) > 1e-4;
      }
    }
    EXPECT_GT(checked, 500u) << name;
    EXPECT_GT(partial, 20u) << name;
    EXPECT_LE(off * 100, checked) << name << ": " << off << " of " << checked;
    // The ground's normal is flat, so only the interpolated point moves (it
    // comes from vertices snapped to 8 sub-pixel bits; the twin's is exact).
    EXPECT_LT(worst_twin, 1e-4) << name;
    std::printf(
        "%s: %zu of %zu ground pixels (%zu in penumbra or umbra) off the double "
        "factors by more than 1e-4; the twin within %g on %zu ground pixels\n",
        name, off, checked, partial, worst_twin, compared);
  }
}

// Opacity units: round(opacity x levels), ties to even, only where some
// caster is semi-opaque; a counter saturates at `levels` units and a
// borrow below zero reads as none.
TEST(Dcs08Opacity, CastersCountWholeUnitsAndCountersSaturateAtTheLevels) {
  pipeline::Scene s = shipped("translucent");
  pipeline::OpacityUnits u = pipeline::opacityUnits(s, 4);
  EXPECT_EQ(u.levels, 4);
  EXPECT_EQ(u.units, (std::vector<int>{2, 3, 1, 0}));  // 0.5, 0.75, 0.25, the ground
  EXPECT_EQ(u.largest, 3);
  s.objects[0].opacity = 0.125;  // 0.5 units: to even, 0 (counted transparent)
  s.objects[1].opacity = 0.375;  // 1.5: to even, 2
  s.objects[2].opacity = 0.3;    // 1.2: 1
  u = pipeline::opacityUnits(s, 4);
  EXPECT_EQ(u.units, (std::vector<int>{0, 2, 1, 0}));
  EXPECT_EQ(u.transparent, 1u);
  EXPECT_EQ(pipeline::opacityUnits(s, 8).units, (std::vector<int>{1, 3, 2, 0}));  // 2.4 -> 2
  const pipeline::Scene opaque = shipped("default");
  u = pipeline::opacityUnits(opaque, 4);
  EXPECT_EQ(u.levels, 1);
  EXPECT_EQ(u.units, (std::vector<int>{1, 0}));  // the bunny, the ground (casts nothing)
  EXPECT_EQ(shaders::saturatedUnits(-1.0f, 4), 0);
  EXPECT_EQ(shaders::saturatedUnits(0.0f, 4), 0);
  EXPECT_EQ(shaders::saturatedUnits(3.0f, 4), 3);
  EXPECT_EQ(shaders::saturatedUnits(4.0f, 4), 4);
  EXPECT_EQ(shaders::saturatedUnits(9.0f, 4), 4);
  EXPECT_EQ(shaders::saturatedUnits(1.0f, 1), 1);
}

// A point light over semi-opaque casters: the hard volumes counted in
// units, V = 1 - min(count, levels) / levels, the reference's one ray to
// the centre on all but 1 in 1,000 pixels; every value a whole quarter.
TEST(Dcs08Opacity, APointLightSumsTheOpacityOfItsHardShadows) {
  pipeline::Scene s = shipped("translucent");
  s.lights[0].radius = 0.0;
  const int size = 96;
  const std::vector<float> v = testing_support::renderTechniqueV(s, "dcs08", {}, size);
  pipeline::ReferenceOptions ro;
  ro.samples = 1;
  ro.jitter = false;
  ro.threads = 2;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, size, size, ro);
  size_t receivers = 0, differ = 0, partial = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!ref.receiver[i]) continue;
    ++receivers;
    differ += v[i] != ref.visibility[i];
    partial += v[i] > 0.0f && v[i] < 1.0f;
    EXPECT_EQ(v[i] * 4.0f, std::round(v[i] * 4.0f)) << i;
  }
  EXPECT_GT(partial, 200u);
  EXPECT_LE(differ * 1000, receivers) << differ << " of " << receivers;
  std::printf("point light: %zu of %zu receivers differ from the reference, %zu partly lit\n",
              differ, receivers, partial);
}

// An opacity that rounds to no units casts nothing: its volumes are drawn
// no times and its edges are dropped (counted), so V is the scene without it.
TEST(Dcs08Opacity, ACasterOfNoUnitsCastsNothing) {
  pipeline::Scene s = shipped("translucent");
  s.objects[0].opacity = 0.1;  // 0.4 units of 4
  pipeline::RenderResult r;
  const std::vector<float> v = testing_support::renderTechniqueV(s, "dcs08", {}, 96, &r);
  pipeline::Scene without = s;
  without.objects[0].casts = false;
  EXPECT_EQ(v, testing_support::renderTechniqueV(without, "dcs08", {}, 96));
  EXPECT_EQ(testing_support::techniqueCounter(r, "casters_rounded_to_transparent"), 1u);
  EXPECT_GT(testing_support::techniqueCounter(r, "edges_of_transparent_casters"), 0u);
}

// The layout rule's edges (counter_layout.hpp): the smallest base whose
// counters hold the largest hard count + 1, among those that fit.
TEST(Dcs08Layout, TheSmallestBaseThatHoldsTheHardCountAndFits) {
  const pipeline::CounterLayout a = pipeline::chooseCounterLayout(64, 4, 0, 6);
  EXPECT_EQ(a.counters.base(), 8);  // 7 >= 6 + 1
  EXPECT_EQ(a.targets, 2);          // 8 channels of 8
  const pipeline::CounterLayout b = pipeline::chooseCounterLayout(64, 4, 0, 7);
  EXPECT_EQ(b.counters.base(), 16);  // 7 < 8: the next base, 15 >= 8
  EXPECT_EQ(b.targets, 3);           // ceil(64 / 6) = 11 channels
  // 63 + 1 needs base 256, whose 64 counters take 22 channels (6 targets):
  // with 4 the largest base that fits, 64, is taken and said to carry.
  const pipeline::CounterLayout c = pipeline::chooseCounterLayout(64, 4, 0, 63);
  EXPECT_EQ(c.counters.base(), 64);
  EXPECT_EQ(c.targets, 4);
  EXPECT_NE(c.reason.find("counters may carry"), std::string::npos) << c.reason;
  EXPECT_EQ(pipeline::chooseCounterLayout(64, 6, 0, 63).counters.base(), 256);
  const pipeline::CounterLayout d = pipeline::chooseCounterLayout(128, 4, 0, 10);
  EXPECT_EQ(d.counters.base(), 8);  // only base 8 fits 128 counters in 4 targets
  EXPECT_NE(d.reason.find("counters may carry"), std::string::npos) << d.reason;
  EXPECT_EQ(pipeline::chooseCounterLayout(16, 1, 64, 0).targets, 1);
  EXPECT_THROW(pipeline::chooseCounterLayout(17, 1, 64, 0), pipeline::InputError);
  // Semi-opaque: a sample can exceed the centre by the largest caster's
  // units. translucent's 6 units + 3 (the 0.75 box) = 9 > 7: base 16.
  const pipeline::CounterLayout e = pipeline::chooseCounterLayout(64, 4, 0, 6, 3);
  EXPECT_EQ(e.counters.base(), 16);
  EXPECT_EQ(e.reason,
            "auto: base 16, the smallest whose counters (at most 15) hold the largest hard count "
            "6 + 3 (a caster's units of opacity past one edge)");
  EXPECT_EQ(pipeline::chooseCounterLayout(64, 4, 0, 4, 3).counters.base(), 8);  // 7 >= 4 + 3
}

// With every rounding it can avoid turned off (exact-float positions,
// per-sample tests; the counters cannot overflow on these scenes) the
// emulation agrees with its double twin on all but a few pixels: float plane
// tests at a caster's own silhouette. The paper's configuration (byte
// positions, the tables) differs by what its formats cost.
TEST(Dcs08Twin, IsTheEmulationWithItsRoundingTurnedOff) {
  for (const char* name : {"default", "overlap", "stacked", "translucent", "disk"}) {
    const pipeline::Scene s = shipped(name);
    const std::vector<float> twin =
        testing_support::renderTechniqueV(s, "dcs08", {{"arithmetic", "exact"}}, 128);
    const std::vector<float> exactish = testing_support::renderTechniqueV(
        s, "dcs08", {{"positions", "float"}, {"coverage", "naive"}}, 128);
    const std::vector<float> paper = testing_support::renderTechniqueV(s, "dcs08", {}, 128);
    size_t differ = 0, paper_differ = 0;
    for (size_t i = 0; i < twin.size(); ++i) {
      differ += twin[i] != exactish[i];
      paper_differ += twin[i] != paper[i];
    }
    EXPECT_LE(differ, 40u) << name;
    EXPECT_GT(paper_differ, differ) << name;  // the bytes and tables cost something
    // The interleave filter in double over the twin's V, in float over the emulation's.
    const std::vector<float> twin_il = testing_support::renderTechniqueV(
        s, "dcs08", {{"arithmetic", "exact"}, {"interleave", "true"}, {"samples", "16"}}, 128);
    const std::vector<float> il = testing_support::renderTechniqueV(
        s, "dcs08",
        {{"positions", "float"}, {"coverage", "naive"}, {"interleave", "true"}, {"samples", "16"}},
        128);
    size_t il_differ = 0;
    for (size_t i = 0; i < twin.size(); ++i)
      il_differ += std::fabs(twin_il[i] - il[i]) > 1e-5f;
    EXPECT_LE(il_differ, 200u) << name;  // a differing V spreads over its 4 x 4 window
    std::printf(
        "%s: the twin differs from the float emulation on %zu pixels, from the paper's "
        "configuration on %zu; interleaved, on %zu\n",
        name, differ, paper_differ, il_differ);
  }
}

// Nine stacked plates: base 8's counters hold 7, so where a sample sees 8
// occluders its counter reads 0 (lit) and carries into the next sample's
// (which may read occluded); the automatic base (16) has room and agrees
// with the twin as closely as the unstacked scenes do. The first pixel
// where the bases part is printed.
TEST(Dcs08Overflow, Base8CarriesWhereNineStackedPlatesOccludeASample) {
  const pipeline::Scene s = shipped("stacked");
  pipeline::RenderResult r8, r16;
  const std::vector<float> v8 =
      testing_support::renderTechniqueV(s, "dcs08", {{"base", "8"}}, 128, &r8);
  const std::vector<float> v16 = testing_support::renderTechniqueV(s, "dcs08", {}, 128, &r16);
  EXPECT_EQ(testing_support::techniqueCounter(r16, "largest_hard_count"), 9u);
  EXPECT_EQ(testing_support::techniqueCounter(r16, "counter_base"), 16u);
  EXPECT_EQ(testing_support::techniqueCounter(r8, "counter_base"), 8u);
  const std::vector<float> twin =
      testing_support::renderTechniqueV(s, "dcs08", {{"arithmetic", "exact"}}, 128);
  size_t differ = 0, first = v8.size(), off8 = 0, off16 = 0;
  for (size_t i = 0; i < v8.size(); ++i) {
    off8 += std::fabs(v8[i] - twin[i]) > 0.02f;
    off16 += std::fabs(v16[i] - twin[i]) > 0.02f;
    if (v8[i] == v16[i]) continue;
    ++differ;
    first = std::min(first, i);
  }
  ASSERT_GT(differ, 0u);
  EXPECT_GT(off8, 2 * off16) << off8 << " " << off16;
  std::printf(
      "base 8 differs from base 16 on %zu pixels; the first is (%zu, %zu): V %g, not %g; "
      "off the twin by > 0.02: base 8 %zu pixels, base 16 %zu\n",
      differ, first % 128, first / 128, v8[first], v16[first], off8, off16);
}

}  // namespace
