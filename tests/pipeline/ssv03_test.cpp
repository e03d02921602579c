// The optimized soft shadow volumes (ssv03): the per-edge term against a
// brute-force count of light points behind the edge, the algorithm's
// identity (hard visibility from the centre minus the signed terms is the
// visible fraction of a convex occluder), the wedges enclosing every point
// with a term, the paper's tables, and the technique: finite V in [0, 1] on
// the issue's scenes, closer to the reference than the 2002 wedges and hard
// shadows, tight and sphere wedges giving the same V with fewer fragments,
// culling shading only receivers inside the halves, light splitting
// converging, the carry-packed targets exact until a channel runs out of
// carry bits, and degenerate configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <glm/geometric.hpp>

#include "pipeline/frame/render.hpp"
#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/ssv03/coverage_tables.hpp"
#include "pipeline/techniques/ssv03/ssv_wedges.hpp"
#include "shaders_cpp/gpu_math.hpp"
#include "shaders_cpp/ssv03/edge_coverage.hpp"
#include "shaders_cpp/ssv03/soft_shadow_volume.hpp"
#include "tests/pipeline/segment_triangle.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using glm::dvec2;
using glm::dvec3;

double exactAtan2(double y, double x) {
  return pipeline::deterministicAtan2(y, x);
}

// Points of the light on a fine grid, each for the same area: the disk of
// radius r facing p (the square grid's cells inside it), or the rect.
struct LightGrid {
  std::vector<dvec3> points;
};
LightGrid diskGrid(const dvec3& p, const dvec3& c, double r, int n) {
  LightGrid g;
  const dvec3 z = glm::normalize(c - p);
  glm::dvec3 t, b;
  shaders::perpendicularFrame(z, t, b);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = (2.0 * (i + 0.5) / n - 1.0) * r, y = (2.0 * (j + 0.5) / n - 1.0) * r;
      if (x * x + y * y > r * r) continue;
      g.points.push_back(c + x * t + y * b);
    }
  }
  return g;
}
LightGrid rectGrid(const dvec3& c, const dvec3& hu, const dvec3& hv, int n) {
  LightGrid g;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      g.points.push_back(c + (2.0 * (i + 0.5) / n - 1.0) * hu + (2.0 * (j + 0.5) / n - 1.0) * hv);
  return g;
}

// The share of the grid's points q for which the edge crosses the triangle
// (p, c, q): the edge lies between p and the segment c-q, so q is beyond
// the edge as p sees it.
double bruteForceTerm(const LightGrid& g, const dvec3& p, const dvec3& c, const dvec3& e0,
                      const dvec3& e1) {
  size_t in = 0;
  for (const dvec3& q : g.points)
    in += testing_support::segmentMeetsTriangle(e0, e1, p, c, q);
  return static_cast<double>(in) / static_cast<double>(g.points.size());
}

// A receiver point on the ground and an edge of length 1.2 between it and
// the light centre c (30% to 110% of the way, so some edges lie beyond the
// light's plane), offset sideways by up to `spread`.
struct RandomEdge {
  dvec3 p, e0, e1;
};
template <class Rng>
RandomEdge randomEdge(Rng& rng, const dvec3& c, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double x[8];
  for (double& v : x)
    v = u(rng);  // drawn in order: argument evaluation order is unspecified
  RandomEdge e;
  e.p = dvec3(2.0 * x[0], 0.0, 2.0 * x[1]);
  const dvec3 mid =
      e.p + (0.3 + 0.4 * (x[2] + 1.0)) * (c - e.p) + dvec3(spread * x[3], 0, spread * x[4]);
  const dvec3 dir = glm::normalize(dvec3(x[5], 0.2 * x[6], x[7]));
  e.e0 = mid - 0.6 * dir;
  e.e1 = mid + 0.6 * dir;
  return e;
}

TEST(EdgeCoverage, DiskTermIsTheShareOfTheLightBeyondTheEdge) {
  std::mt19937_64 rng(3);
  const dvec3 c(0.0, 4.0, 0.0);
  const double r = 0.5;
  int nonzero = 0;
  for (int n = 0; n < 60; ++n) {
    const RandomEdge e = randomEdge(rng, c, 0.3);
    const double term = shaders::diskBeyondFraction(
        shaders::projectToSphereLight(e.p, c, r, e.e0, e.e1), exactAtan2);
    const double brute = bruteForceTerm(diskGrid(e.p, c, r, 300), e.p, c, e.e0, e.e1);
    EXPECT_NEAR(term, brute, 4e-3) << n;
    nonzero += term > 0.01;
  }
  EXPECT_GT(nonzero, 15);
}

TEST(EdgeCoverage, RectTermIsTheShareOfTheLightBeyondTheEdge) {
  std::mt19937_64 rng(5);
  const dvec3 c(0.2, 4.0, -0.1), hu(0.6, 0.0, 0.0), hv(0.0, 0.1, 0.3);  // tilted, 0.6 x ~0.32
  const dvec3 un = glm::normalize(hu), vn = glm::normalize(hv);
  int nonzero = 0;
  for (int n = 0; n < 60; ++n) {
    const RandomEdge e = randomEdge(rng, c, 0.4);
    const double term = shaders::squareBeyondFraction(
        shaders::projectToRectLight(e.p, c, un, vn, glm::length(hu), glm::length(hv), e.e0, e.e1));
    const double brute = bruteForceTerm(rectGrid(c, hu, hv, 300), e.p, c, e.e0, e.e1);
    EXPECT_NEAR(term, brute, 4e-3) << n;
    nonzero += term > 0.01;
  }
  EXPECT_GT(nonzero, 15);
}

// The algorithm's identity for one convex loop: V = [centre visible] minus
// the terms of edges whose quad plane has p outside, plus those with p
// inside, is the visible share of the light.
TEST(EdgeCoverage, HardVisibilityMinusSignedTermsIsTheVisibleShare) {
  const pipeline::TriangleMesh quad = [] {
    pipeline::TriangleMesh m;
    for (const dvec3& v :
         {dvec3(-0.4, 2, -0.3), dvec3(0.5, 2, -0.2), dvec3(0.3, 2.1, 0.4), dvec3(-0.3, 1.9, 0.3)})
      m.positions.emplace_back(v);
    m.triangles = {{0, 2, 1}, {0, 3, 2}};  // facing up
    return m;
  }();
  const dvec3 c(0.1, 4.0, 0.0);
  const pipeline::EdgeAdjacency adj = pipeline::buildEdgeAdjacency(quad);
  const auto sil = pipeline::silhouetteEdges(adj, pipeline::trianglesFacing(quad, c));
  ASSERT_EQ(sil.size(), 4u);
  for (const bool rect : {false, true}) {
    const dvec3 hu(0.5, 0, 0), hv(0, 0, 0.4);
    const double r = 0.5;
    for (int i = -8; i <= 8; ++i) {
      const double x = 0.2 * i;
      const dvec3 p(x, 0.0, 0.3 * x);
      // The centre hidden iff the segment p-c crosses the quad.
      const bool hidden =
          testing_support::segmentMeetsTriangle(
              p, c, dvec3(quad.positions[0]), dvec3(quad.positions[2]), dvec3(quad.positions[1])) ||
          testing_support::segmentMeetsTriangle(p, c, dvec3(quad.positions[0]),
                                                dvec3(quad.positions[3]), dvec3(quad.positions[2]));
      double v = hidden ? 0.0 : 1.0;
      for (const auto& e : sil) {
        const dvec3 e0(quad.positions[e.from]), e1(quad.positions[e.to]);
        const dvec3 n = glm::cross(e0 - e1, e0 - c);  // out of the volume
        const double term =
            rect ? shaders::squareBeyondFraction(shaders::projectToRectLight(
                       p, c, glm::normalize(hu), glm::normalize(hv), 0.5, 0.4, e0, e1))
                 : shaders::diskBeyondFraction(shaders::projectToSphereLight(p, c, r, e0, e1),
                                               exactAtan2);
        v += glm::dot(n, p - e0) <= 0.0 ? term : -term;
      }
      // Brute force: light points whose ray to p misses the quad.
      const LightGrid g = rect ? rectGrid(c, hu, hv, 300) : diskGrid(p, c, r, 300);
      double lit = 0.0;
      for (const dvec3& q : g.points) {
        const bool blocked =
            testing_support::segmentMeetsTriangle(p, q, dvec3(quad.positions[0]),
                                                  dvec3(quad.positions[2]),
                                                  dvec3(quad.positions[1])) ||
            testing_support::segmentMeetsTriangle(
                p, q, dvec3(quad.positions[0]), dvec3(quad.positions[3]), dvec3(quad.positions[2]));
        lit += blocked ? 0.0 : 1.0;
      }
      EXPECT_NEAR(v, lit / static_cast<double>(g.points.size()), 5e-3)
          << (rect ? "rect" : "sphere") << " x = " << x;
    }
  }
}

TEST(EdgeCoverage, FloatProgramIsTheDoubleOneToSinglePrecision) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const dvec3 c(0.0, 4.0, 0.0);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const dvec3 p(2.0 * u(rng), 0.0, 2.0 * u(rng));
    const dvec3 mid = p + 0.6 * (c - p) + dvec3(0.4 * u(rng), 0, 0.4 * u(rng));
    const dvec3 dir = glm::normalize(dvec3(u(rng), 0.2 * u(rng), u(rng)));
    const dvec3 e0 = mid - 0.5 * dir, e1 = mid + 0.5 * dir;
    const double d =
        shaders::diskBeyondFraction(shaders::projectToSphereLight(p, c, 0.5, e0, e1), exactAtan2);
    const float f =
        shaders::diskBeyondFraction(shaders::projectToSphereLight(glm::vec3(p), glm::vec3(c), 0.5f,
                                                                  glm::vec3(e0), glm::vec3(e1)),
                                    shaders::atan2Approx);
    worst = std::max(worst, std::abs(d - f));
  }
  EXPECT_LT(worst, 2e-5);
}

TEST(GpuMath, Atan2ApproxIsWithinTenMicroradians) {
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double a = -pipeline::kPi + 2.0 * pipeline::kPi * (i + 0.5) / 100000.0;
    const pipeline::SinCos sc = pipeline::deterministicSinCos(a);
    const float got = shaders::atan2Approx(static_cast<float>(sc.sin), static_cast<float>(sc.cos));
    worst = std::max(worst, std::abs(got - a));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(worst, 1e-7);  // an approximation, not libm
  EXPECT_EQ(shaders::atan2Approx(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(shaders::atan2Approx(0.0f, 1.0f), 0.0f);
  EXPECT_EQ(shaders::atan2Approx(1.0f, 0.0f), 1.57079637f);
  EXPECT_EQ(shaders::atan2Approx(0.0f, -1.0f), 3.14159274f);
}

TEST(CoverageTables, SplitTableDigitsAndTheTablesAtTheirEdges) {
  const raster::ColorSurface split = pipeline::splitTable({4, 3});
  auto digits = [&](int i) { return split.row(0) + 4 * i; };
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(digits(0)[c], 0);
    EXPECT_EQ(digits(1023)[c], 7);  // 4095
  }
  // Entry 512: round(512 * 4095 / 1023) = 2050 = 2 + 0*8 + 0*64 + 4*512 (R first).
  EXPECT_EQ(digits(512)[0], 2);
  EXPECT_EQ(digits(512)[1], 0);
  EXPECT_EQ(digits(512)[2], 0);
  EXPECT_EQ(digits(512)[3], 4);
  const raster::ColorSurface older = pipeline::splitTable({1, 6});
  EXPECT_EQ(older.row(0)[4 * 1023], 63);
  EXPECT_EQ(older.row(0)[4 * 512 + 1], 0);
  EXPECT_EQ(older.row(0)[4 * 512], 32);  // round(512 * 63 / 1023) = 31.53 -> 32
  // The sector tables: 0 on the diagonal, the half disk / half square at
  // opposite angles, the same at -pi and pi.
  EXPECT_EQ(pipeline::sphereSectorValue(1.0, 1.0), 0.0);
  EXPECT_NEAR(pipeline::sphereSectorValue(-pipeline::kPi, pipeline::kPi), 0.0, 1e-15);
  EXPECT_NEAR(pipeline::sphereSectorValue(-1.0, pipeline::kPi - 1.0), 1.0, 1e-15);
  EXPECT_NEAR(pipeline::squareSectorValue(0.0, pipeline::kPi / 2.0), 0.5, 1e-12);
  EXPECT_NEAR(pipeline::squareSectorValue(-pipeline::kPi / 4.0, pipeline::kPi / 4.0), 0.5, 1e-12);
  EXPECT_NEAR(pipeline::squareSectorValue(0.0, pipeline::kPi / 4.0), 0.25, 1e-12);
  // The cube map: +X's centre column holds angles near 0 (0.5 in the table),
  // -X's middle rows straddle the jump at pi (just under 1 and just over 0).
  const pipeline::AngleCubeMap& cube = pipeline::angleCubeMap();
  const float near0 = cube.texture.fetch(64, 64, 0).r;
  EXPECT_NEAR(near0, 0.5, 0.01);
  const float above = cube.texture.fetch(64, 63, 1).r, below = cube.texture.fetch(64, 64, 1).r;
  EXPECT_GT(above, 0.99f);
  EXPECT_LT(below, 0.01f);
}

// The lut program's term per edge against the analytic one (double, exact
// atan2), on random edges over the light, for both lights and both cube-map
// filters. Where the bound comes from (angles per end, d term / d theta at
// most 1 / (2 pi) for the disk, 1/4 for the square, whose sector grows by
// r^2 / 2 <= 1 per radian of its area 4):
//   nearest: the cube map returns the angle of the texel centre, within half
//     a texel, 1/128 of t = y/|x| on a face, so within 1/128 rad;
//   bilinear: exact to the interpolation of atan over a texel (< 3e-5 rad)
//     and the 8-bit sub-texel weight (1/512 texel, 3e-5 rad), except in the
//     last half texel of a face (clamped: 1/256 rad) and across atan2's jump
//     at pi on the -X face, where it blends +pi with -pi (the seam);
//   both: R16 angles (5e-5 rad), the sector table's 8-bit sub-texel weight
//     (1/512 of 2 pi / 255 rad) and its own quantisation (R16: 1/131070;
//     the rect's R8: 1/510), and its bilinear filter across the kinks at
//     zero and half-turn angles (edges within two texels of those skipped).
struct LutError {
  double worst = 0.0, worst_seam = 0.0;
  int edges = 0, seam = 0;
};

LutError lutAgainstAnalytic(bool rect, raster::Filter angle_filter) {
  pipeline::AngleCubeMap const& cube = pipeline::angleCubeMap();
  const raster::Texture sector =
      raster::Texture::tex2D(rect ? pipeline::squareSectorTable() : pipeline::sphereSectorTable());
  shaders::SsvTables tables;
  tables.angle_cube = &cube.texture;
  tables.sector = &sector;
  tables.angle_sampler = raster::SamplerState{angle_filter};
  const raster::PrecisionModel model;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double texel = 2.0 * pipeline::kPi / 255.0;
  LutError e;
  for (int n = 0; n < 20000; ++n) {
    shaders::ProjectedEdge<double> edge;
    edge.visible = true;
    edge.p0 = dvec2(u(rng), u(rng));
    edge.p1 = dvec2(u(rng), u(rng));
    if (!rect && (glm::length(edge.p0) > 1.0 || glm::length(edge.p1) > 1.0)) continue;
    const double a0 = std::atan2(edge.p0.y, edge.p0.x), a1 = std::atan2(edge.p1.y, edge.p1.x);
    double turn = std::fabs(a0 - a1);
    turn = std::min(turn, 2.0 * pipeline::kPi - turn);
    if (turn < 2.0 * texel || turn > pipeline::kPi - 2.0 * texel) continue;  // the kinks
    const double exact =
        rect ? shaders::squareBeyondFraction(edge) : shaders::diskBeyondFraction(edge, exactAtan2);
    const double lut =
        shaders::lutTerm(tables, model, rect, glm::vec2(edge.p0), glm::vec2(edge.p1));
    const double err = std::fabs(lut - exact);
    const bool near_seam = pipeline::kPi - std::max(std::fabs(a0), std::fabs(a1)) < 1.0 / 64.0;
    if (near_seam) {
      ++e.seam;
      e.worst_seam = std::max(e.worst_seam, err);
    } else {
      ++e.edges;
      e.worst = std::max(e.worst, err);
    }
  }
  return e;
}

TEST(Ssv03Lut, PerEdgeWithinTheTablesBoundOfTheAnalyticTerm) {
  for (const bool rect : {false, true}) {
    const double table = rect ? 1.0 / 510.0 : 1.0 / 131070.0;
    const double slope = rect ? 0.25 : 1.0 / (2.0 * pipeline::kPi);
    const double weights = 2.0 * (2.0 * pipeline::kPi / 255.0 / 512.0) * slope;
    const LutError nearest = lutAgainstAnalytic(rect, raster::Filter::Nearest);
    const LutError bilinear = lutAgainstAnalytic(rect, raster::Filter::Bilinear);
    std::printf("rect %d nearest %.6f (seam %.6f) bilinear %.6f (seam %.6f), %d + %d edges\n", rect,
                nearest.worst, nearest.worst_seam, bilinear.worst, bilinear.worst_seam,
                nearest.edges, nearest.seam);
    const double nearest_bound = 2.0 * (1.0 / 128.0 + 5e-5) * slope + weights + table;
    const double bilinear_bound = 2.0 * (1.0 / 256.0 + 5e-5) * slope + weights + table;
    EXPECT_LE(nearest.worst, nearest_bound) << rect;
    EXPECT_LE(nearest.worst_seam, nearest_bound) << rect;  // nearest has no seam
    EXPECT_LE(bilinear.worst, bilinear_bound) << rect;
    EXPECT_GT(bilinear.worst_seam, 0.1) << rect;  // the seam
    EXPECT_GT(nearest.edges, 5000);
    EXPECT_GT(nearest.seam, 20);
  }
}

// Every point with a term above 0 lies inside its edge's wedge, for the
// sphere's wedges, the rect's pyramids and the rect's bounding sphere.
TEST(SsvWedges, EncloseEveryPointWithATerm) {
  const pipeline::TriangleMesh box = pipeline::makeBox(0.5, 0.1, 0.4);
  const pipeline::EdgeAdjacency adj = pipeline::buildEdgeAdjacency(box);
  const pipeline::WedgeBounds bounds{{-8, -8, -8}, {8, 8, 8}};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int kind = 0; kind < 3; ++kind) {
    pipeline::SoftShadowLight light;
    light.rect = kind > 0;
    light.center = dvec3(0.4, 2.5, 0.3);
    light.radius = 0.6;
    light.half_u = dvec3(0.5, 0.0, 0.1);
    light.half_v = dvec3(0.0, 0.0, 0.35);
    light.half_v = light.half_v - glm::dot(light.half_v, glm::normalize(light.half_u)) *
                                      glm::normalize(light.half_u);
    pipeline::SoftShadowWedgeOptions options;
    options.tight_rect = kind == 1;
    pipeline::SoftShadowWedgeStats st;
    const auto wedges =
        pipeline::buildSoftShadowWedges(box, adj, light, bounds, dvec3(0, 2, 6), options, &st);
    ASSERT_GE(wedges.size(), 4u) << kind;
    EXPECT_EQ(st.through_light, 0u);
    int with_term = 0;
    for (int n = 0; n < 20000; ++n) {
      const dvec3 p(3.0 * u(rng), -0.5 + 1.2 * u(rng), 3.0 * u(rng));
      for (const auto& w : wedges) {
        const double term =
            light.rect
                ? shaders::squareBeyondFraction(shaders::projectToRectLight(
                      p, light.center, glm::normalize(light.half_u), glm::normalize(light.half_v),
                      glm::length(light.half_u), glm::length(light.half_v), w.e0, w.e1))
                : shaders::diskBeyondFraction(
                      shaders::projectToSphereLight(p, light.center, light.radius, w.e0, w.e1),
                      exactAtan2);
        if (term <= 1e-12) continue;
        ++with_term;
        for (const pipeline::WedgePlane& plane : w.planes)
          ASSERT_LE(plane.distance(p), 1e-9) << "kind " << kind << " term " << term;
      }
    }
    EXPECT_GT(with_term, 500) << kind;
  }
}

std::vector<float> renderV(const pipeline::Scene& scene,
                           const std::map<std::string, std::string>& set, int size,
                           pipeline::RenderResult* keep = nullptr) {
  return testing_support::renderTechniqueV(scene, "ssv03", set, size, keep);
}

using testing_support::techniqueCounter;
using Settings = std::map<std::string, std::string>;

uint64_t passFragments(const pipeline::RenderResult& r, const std::string& pass) {
  uint64_t total = 0;
  for (const pipeline::PassRecord& p : r.passes)
    if (p.name == pass) total += p.counters.fragments_shaded;
  return total;
}

pipeline::Scene shippedScene(const std::string& name) {
  return pipeline::loadScene(testing_support::dataPath("scenes/" + name + ".json"));
}

// The resolve clamps V to [0, 1], so V's range proves nothing; its counters
// do: V is never above 1 before the clamp (no light where none is), never
// non-finite, no edge term is non-finite, and on a single convex caster (the
// cylinder) V never goes below 0 either (no overlapping loops to sum past
// black; the default scene's concave bunny does, on 15-19 of 2,304 pixels).
TEST(Ssv03Technique, NoGuardFiresOnTheIssueScenes) {
  const std::vector<std::map<std::string, std::string>> variants = {
      {}, {{"program", "lut"}}, {{"target", "float32"}}, {{"channels", "1"}, {"carry_bits", "2"}}};
  for (const char* name : {"default", "cylinder", "overlap", "acute", "teapots"}) {
    const pipeline::Scene s = shippedScene(name);
    for (const auto& set : variants) {
      pipeline::RenderResult r;
      const auto v = renderV(s, set, 48, &r);
      EXPECT_EQ(testing_support::techniqueCounter(r, "v_above_one"), 0u) << name;
      EXPECT_EQ(testing_support::techniqueCounter(r, "v_not_finite"), 0u) << name;
      EXPECT_EQ(testing_support::techniqueCounter(r, "non_finite_terms"), 0u) << name;
      if (std::string(name) == "cylinder") {
        EXPECT_EQ(testing_support::techniqueCounter(r, "v_below_zero"), 0u);
      }
      if (std::string(name) == "default") {
        EXPECT_GT(testing_support::techniqueCounter(r, "v_below_zero"), 0u);  // the counter works
      }
      size_t soft = 0;
      for (float x : v)
        soft += x > 0.0f && x < 1.0f;
      EXPECT_GT(soft, 10u) << name;
    }
  }
}

pipeline::ErrorStats penumbraError(const std::vector<float>& v, const pipeline::Reference& ref) {
  return pipeline::compareVisibility(v, ref.visibility, ref.receiver).penumbra;
}

// On the cylinder both soft techniques keep a line of V ~ 1/2 on the
// caster's own dark side next to its terminator (the single silhouette: the
// body itself hides the rest), which dominates the RMSE at this size; the
// mean error shows the difference there.
TEST(Ssv03Technique, CloserToTheReferenceThanWedge02AndHardShadows) {
  for (const char* name : {"default", "overlap", "cylinder"}) {
    const pipeline::Scene s = shippedScene(name);
    pipeline::ReferenceOptions ro;
    ro.samples = 64;
    const pipeline::Reference ref = pipeline::computeReference(s, 0, 96, 96, ro);
    const bool mean = std::string(name) == "cylinder";
    auto error = [&](const std::vector<float>& v) {
      const pipeline::ErrorStats e = penumbraError(v, ref);
      return mean ? e.mae : e.rmse;
    };
    auto other = [&](const char* technique) {
      pipeline::RenderOptions o;
      o.technique = technique;
      o.width = o.height = 96;
      return error(pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels);
    };
    const double hard = other("hard-sv"), wedge = other("wedge02");
    for (const char* program : {"analytic", "lut"}) {
      const double ssv = error(renderV(s, {{"program", program}}, 96));
      EXPECT_LT(ssv, 0.8 * wedge) << name << " " << program << ": " << ssv << " vs " << wedge;
      EXPECT_LT(ssv, 0.5 * hard) << name << " " << program << ": " << ssv << " vs " << hard;
    }
  }
}

// The wedges only bound the terms: the sphere through the rect's corners
// gives bigger wedges and the same V, the pyramids fewer fragments.
TEST(Ssv03Technique, TightRectWedgesShadeFewerFragmentsForTheSameV) {
  const pipeline::Scene s = shippedScene("overlap");
  pipeline::RenderResult tight_r, sphere_r;
  // With float positions the terms vanish wherever the tight wedges cull
  // (with RGBA16F positions a receiver just outside a tight wedge can read
  // a rounded position with a tiny term). The exception: receivers on a
  // caster's own silhouette lie on the quad plane, and which half claims
  // them depends on the depth the half's cap interpolates there, which
  // differs in the last bit between the two wedges' caps (the paper's
  // remark that the centre polygons must match the volume's quads).
  const auto tight = renderV(s, {{"wedges", "tight"}, {"positions", "float"}}, 96, &tight_r);
  const auto sphere = renderV(s, {{"wedges", "sphere"}, {"positions", "float"}}, 96, &sphere_r);
  size_t differ = 0;
  for (size_t i = 0; i < tight.size(); ++i)
    differ += tight[i] != sphere[i];
  EXPECT_LE(differ, tight.size() / 1000) << differ;
  const uint64_t ft = passFragments(tight_r, "wedge halves");
  const uint64_t fs = passFragments(sphere_r, "wedge halves");
  EXPECT_LT(static_cast<double>(ft), 0.8 * static_cast<double>(fs)) << ft << " vs " << fs;
}

TEST(Ssv03Technique, CullingShadesOnlyReceiversInsideTheHalves) {
  const pipeline::Scene& s = testing_support::defaultScene();
  pipeline::RenderResult on_r, off_r;
  const auto on = renderV(s, {{"positions", "float"}}, 96, &on_r);
  const auto off = renderV(s, {{"positions", "float"}, {"culling", "false"}}, 96, &off_r);
  const uint64_t shaded = techniqueCounter(on_r, "half_fragments_shaded");
  const uint64_t inside = techniqueCounter(on_r, "half_fragments_inside");
  ASSERT_GT(inside, 1000u);
  EXPECT_LE(static_cast<double>(shaded), 1.02 * static_cast<double>(inside));
  EXPECT_GT(techniqueCounter(off_r, "half_fragments_shaded"), 3 * shaded);
  // Only receivers within rounding of a half's planes can be classified
  // differently by the rasterizer and by the program's plane test.
  double sum = 0.0;
  for (size_t i = 0; i < on.size(); ++i)
    sum += std::abs(static_cast<double>(on[i]) - off[i]);
  EXPECT_LT(sum / static_cast<double>(on.size()), 1e-3);
}

TEST(Ssv03Technique, SplittingTheRectLightConvergesToTheReference) {
  const pipeline::Scene s = shippedScene("overlap");
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, 64, 64, ro);
  const double e1 = penumbraError(renderV(s, {{"split", "1"}}, 64), ref).rmse;
  const double e2 = penumbraError(renderV(s, {{"split", "2"}}, 64), ref).rmse;
  const double e3 = penumbraError(renderV(s, {{"split", "3"}}, 64), ref).rmse;
  EXPECT_LT(e2, 0.7 * e1);
  EXPECT_LT(e3, e2);
  EXPECT_THROW(renderV(testing_support::defaultScene(), {{"split", "2"}}, 32),
               pipeline::InputError);  // a sphere light
}

TEST(SsvWedges, SilhouetteLoopsAreTheEdgeGraphsComponents) {
  using E = pipeline::SilhouetteEdge;
  // Two squares, the second drawn as two triangles sharing vertex 10
  // (a bow tie: one component).
  const std::vector<E> edges = {{0, 1, 1},   {1, 2, 1},   {2, 3, 1},   {3, 0, 1},   {10, 11, 1},
                                {11, 12, 1}, {12, 10, 1}, {10, 13, 2}, {13, 14, 1}, {14, 10, 1}};
  const auto loops = pipeline::silhouetteLoops(edges);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), 4u);
  EXPECT_EQ(loops[1].size(), 6u);
  EXPECT_EQ(loops[1][3].multiplicity, 2);
  // The default scene's bunny silhouette from its light.
  const pipeline::Scene& s = testing_support::defaultScene();
  const auto& bunny = s.objects[0].mesh;
  const auto sil = pipeline::silhouetteEdges(pipeline::buildEdgeAdjacency(bunny),
                                             pipeline::trianglesFacing(bunny, s.lights[0].center));
  size_t total = 0;
  for (const auto& loop : pipeline::silhouetteLoops(sil))
    total += loop.size();
  EXPECT_EQ(total, sil.size());
}

// With one silhouette loop the approximation with the float total is the
// sum, bit for bit; on the scene made for it (two casters overlapping as the
// light sees them) it is closer to the reference.
TEST(Ssv03Technique, OverlapApproximationMergesLoops) {
  const pipeline::Scene cylinder = shippedScene("cylinder");
  pipeline::RenderResult r;
  const auto merged =
      renderV(cylinder, {{"overlap", "approximate"}, {"overlap_total", "float32"}}, 64, &r);
  EXPECT_EQ(techniqueCounter(r, "silhouette_loops"), 1u);
  EXPECT_EQ(merged, renderV(cylinder, {}, 64));
  const pipeline::Scene s = shippedScene("overlap");
  pipeline::ReferenceOptions ro;
  ro.samples = 64;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, 96, 96, ro);
  const double sum = penumbraError(renderV(s, {}, 96), ref).rmse;
  const double approx = penumbraError(renderV(s, {{"overlap", "approximate"}}, 96, &r), ref).rmse;
  EXPECT_EQ(techniqueCounter(r, "silhouette_loops"), 2u);
  EXPECT_LT(approx, 0.85 * sum) << approx << " vs " << sum;
}

// The paper's layout (the loop in r/g, the total in b/a) against the float
// total with the same loop packing (2 x 5 data bits): they differ only by
// the total's 16-bit rounding. A merge moves T by at most the rounding of
// the one before it (max(T, c) + min(T, c)/2 is 1-Lipschitz in T), so after
// n loops |dV| <= n / 2 / 65535 plus float's last bits. One loop is the
// sum rounded once.
TEST(Ssv03Technique, ThePapersOverlapBuffersRoundOnlyTheTotal) {
  const Settings same_loop = {{"channels", "2"}, {"carry_bits", "3"}};
  auto worst = [](const std::vector<float>& a, const std::vector<float>& b, int& differing) {
    double w = 0.0;
    differing = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      const double d = std::abs(static_cast<double>(a[i]) - b[i]);
      w = std::max(w, d);
      differing += d > 0.0;
    }
    return w;
  };
  int differing = 0;
  const pipeline::Scene cylinder = shippedScene("cylinder");
  const auto one = renderV(cylinder, {{"overlap", "approximate"}}, 64);
  EXPECT_LE(worst(one, renderV(cylinder, same_loop, 64), differing), 0.5 / 65535 + 1e-7);
  EXPECT_GT(differing, 100);
  for (const char* name : {"overlap", "default"}) {
    const pipeline::Scene s = shippedScene(name);
    pipeline::RenderResult r;
    const auto paper = renderV(s, {{"overlap", "approximate"}}, 96, &r);
    Settings float_total = same_loop;
    float_total["overlap"] = "approximate";
    float_total["overlap_total"] = "float32";
    const double n = static_cast<double>(techniqueCounter(r, "silhouette_loops"));
    EXPECT_LE(worst(paper, renderV(s, float_total, 96), differing), n * 0.5 / 65535 + 1e-6) << name;
    EXPECT_GT(differing, 100) << name;
  }
}

// A loop channel that reaches 255 has lost counts: the merge counts those
// pixels. The default 3 carry bits (8 levels per channel) hold the overlap
// scene's loops at 96²; 1 carry bit does not.
TEST(Ssv03Technique, TheLoopsSaturatedChannelsAreCounted) {
  const pipeline::Scene s = shippedScene("overlap");
  pipeline::RenderResult r;
  renderV(s, {{"overlap", "approximate"}}, 96, &r);
  EXPECT_EQ(techniqueCounter(r, "loop_pixels_saturated"), 0u);
  renderV(s, {{"overlap", "approximate"}, {"loop_carry_bits", "1"}}, 96, &r);
  EXPECT_GT(techniqueCounter(r, "loop_pixels_saturated"), 100u);
}

}  // namespace
