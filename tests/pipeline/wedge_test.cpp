// pipeline/wedges and the wedge02 technique: each wedge's front and back
// planes pass through its edge and through f = c - r n and b = c + r n; the
// light intensity is 1 on the front plane, 0 on the back plane and the same
// from both wedges on a shared side plane; the technique's V is finite and
// in [0, 1] on the issue's scenes, the R16_SINT buffer is the float32 one up
// to its per-fragment rounding, the R8_SINT one is the R16 one until a sum
// passes -128, the soft shadow is closer to the reference than the hard
// one, extra wedges at acute vertices lower the error, and a wedge holding
// the eye is still counted (wedge02 and ssv03).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/geometric.hpp>

#include "pipeline/frame/render.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/wedge02/penumbra_wedges.hpp"
#include "pipeline/techniques/wedge02/wedge_constants.hpp"
#include "tests/pipeline/degenerate_scenes.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

// The unit box lit from above: its top face's four edges are the
// silhouette, a closed loop with four shared side planes.
std::vector<pipeline::PenumbraWedge> boxWedges(pipeline::WedgeStats* stats = nullptr) {
  static const pipeline::TriangleMesh box = pipeline::makeBox(1.0, 1.0, 1.0);
  const pipeline::WedgeBounds bounds{{-10, -10, -10}, {10, 12, 10}};
  return pipeline::buildPenumbraWedges(box, pipeline::buildEdgeAdjacency(box), {0.3, 6.0, 0.2}, 0.5,
                                       bounds, {}, stats);
}

TEST(Wedges, PlanesThroughTheEdgeAndTheLightsExtremes) {
  pipeline::WedgeStats st;
  const auto wedges = boxWedges(&st);
  ASSERT_EQ(wedges.size(), 4u);
  EXPECT_EQ(st.shared_sides, 4u);
  EXPECT_EQ(st.own_sides, 0u);
  EXPECT_EQ(st.sides_cross, 0u);
  const glm::dvec3 c(0.3, 6.0, 0.2);
  for (const auto& w : wedges) {
    const glm::dvec3 f = c - 0.5 * w.quad_normal, b = c + 0.5 * w.quad_normal;
    for (const glm::dvec3& p : {w.e0, w.e1}) {
      EXPECT_NEAR(w.front.distance(p), 0.0, 1e-12);
      EXPECT_NEAR(w.back.distance(p), 0.0, 1e-12);
    }
    EXPECT_NEAR(w.front.distance(f), 0.0, 1e-12);
    EXPECT_NEAR(w.back.distance(b), 0.0, 1e-12);
    // n is perpendicular to the quad (edge and light) and points out of the
    // volume: away from the box's centre line.
    EXPECT_NEAR(glm::dot(w.quad_normal, w.e1 - w.e0), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(w.quad_normal, w.e0 - c), 0.0, 1e-12);
    EXPECT_GT(glm::dot(w.quad_normal, 0.5 * (w.e0 + w.e1) - glm::dvec3(0, 1, 0)), 0.0);
    // Beyond the edge on its quad: inside; the light: outside (the quadrant
    // of the two planes away from it).
    const glm::dvec3 mid = 0.5 * (w.e0 + w.e1);
    EXPECT_TRUE(pipeline::insideWedge(w, mid + 0.5 * (mid - c)));
    EXPECT_FALSE(pipeline::insideWedge(w, c));
    EXPECT_FALSE(w.triangles.empty());
  }
}

// A plate on edge lit from just outside its corner (0.5, y, 0.02): the top,
// +x and +z faces face the light, and the silhouette is the six-edge outline
// of the three, one of them the vertical edge at (0.5, y, -0.02), within
// 1.4 degrees of the direction to the light: dropped, which breaks the loop
// unless its neighbours are joined across it.
TEST(Wedges, DroppedParallelEdgesAreBridged) {
  const pipeline::TriangleMesh plate = [] {
    pipeline::TriangleMesh m = pipeline::makeBox(0.5, 0.5, 0.02);
    for (glm::vec3& p : m.positions)
      p.y += 0.8f;
    return m;
  }();
  const auto adj = pipeline::buildEdgeAdjacency(plate);
  const glm::dvec3 light(0.52, 3.0, 0.04);
  const pipeline::WedgeBounds bounds{{-10, -10, -10}, {10, 10, 10}};
  pipeline::WedgeOptions options;
  options.parallel_degrees = 3.0;
  pipeline::WedgeStats open, bridged;
  options.connect_parallel = false;
  pipeline::buildPenumbraWedges(plate, adj, light, 0.2, bounds, options, &open);
  options.connect_parallel = true;
  pipeline::buildPenumbraWedges(plate, adj, light, 0.2, bounds, options, &bridged);
  EXPECT_EQ(open.silhouette_edges, 6u);
  EXPECT_EQ(open.dropped_parallel, 1u);
  EXPECT_EQ(open.wedges, 5u);
  EXPECT_EQ(open.joints, 4u);  // the loop is broken where it was
  EXPECT_GE(open.own_sides, 2u);
  EXPECT_EQ(open.connected, 0u);
  EXPECT_EQ(bridged.dropped_parallel, 1u);
  EXPECT_EQ(bridged.connected, 1u);  // the neighbour that moved to meet the other
  EXPECT_EQ(bridged.wedges, 5u);
  EXPECT_EQ(bridged.joints, 5u);  // closed again (a joint may still get own planes)
}

TEST(Wedges, IntensityIsOneOnFrontZeroOnBackAndContinuousAcrossSharedSides) {
  const auto wedges = boxWedges();
  const glm::dvec3 c(0.3, 6.0, 0.2);
  for (const auto& w : wedges) {
    const glm::dvec3 mid = 0.5 * (w.e0 + w.e1);
    const glm::dvec3 x = mid + 0.8 * (mid - c);  // on the quad, inside
    const double s_mid = pipeline::wedgeLightIntensity(w, x);
    EXPECT_GT(s_mid, 0.2);
    EXPECT_LT(s_mid, 0.8);
    EXPECT_NEAR(pipeline::wedgeLightIntensity(w, x - w.front.distance(x) * w.front.n), 1.0, 1e-9);
    EXPECT_NEAR(pipeline::wedgeLightIntensity(w, x - w.back.distance(x) * w.back.n), 0.0, 1e-9);
  }
  // Wedge i's right plane is wedge j's left plane at their common vertex:
  // both give the same s there.
  int shared = 0;
  for (const auto& a : wedges) {
    for (const auto& b : wedges) {
      if (a.e1 != b.e0) continue;
      EXPECT_NEAR(glm::dot(a.right.n, b.left.n), -1.0, 1e-12);
      const glm::dvec3 v = a.e1;
      glm::dvec3 x = v + 0.8 * (v - c);
      x -= a.right.distance(x) * a.right.n;  // onto the shared plane
      ASSERT_TRUE(pipeline::insideWedge(a, x, 1e-9));
      ASSERT_TRUE(pipeline::insideWedge(b, x, 1e-9));
      EXPECT_NEAR(pipeline::wedgeLightIntensity(a, x), pipeline::wedgeLightIntensity(b, x), 1e-9);
      ++shared;
    }
  }
  EXPECT_EQ(shared, 4);
}

// The program's constants in double, exactly the float ones: the double
// program on them differs from the float one by the float evaluation alone.
shaders::WedgeConstantsT<double> promoted(const shaders::WedgeConstants& f) {
  shaders::WedgeConstantsT<double> d;
  for (int i = 0; i < 4; ++i)
    d.planes[i] = glm::dvec4(f.planes[i]);
  d.left_dir = glm::dvec3(f.left_dir);
  d.right_dir = glm::dvec3(f.right_dir);
  d.edge_dir = glm::dvec3(f.edge_dir);
  d.inv_front_left = f.inv_front_left, d.inv_back_left = f.inv_back_left;
  d.inv_front_right = f.inv_front_right, d.inv_back_right = f.inv_back_right;
  d.inv_left_edge = f.inv_left_edge, d.inv_right_edge = f.inv_right_edge;
  return d;
}

// An interval of non-negative reals, each operation widened by float's
// rounding (u = 2^-24) and a margin for double's own.
struct Interval {
  double lo, hi;
  static constexpr double kDown = 1.0 - 0x1p-24 - 1e-15, kUp = 1.0 + 0x1p-24 + 1e-15;
  Interval operator+(const Interval& b) const { return {(lo + b.lo) * kDown, (hi + b.hi) * kUp}; }
  Interval operator*(const Interval& b) const { return {lo * b.lo * kDown, hi * b.hi * kUp}; }
  Interval operator/(const Interval& b) const { return {lo / b.hi * kDown, hi / b.lo * kUp}; }
};

// Where the float program's distance t = |(n . p + d) inv| can lie: the
// sum (((nx px + ny py) + nz pz) + d) is off by at most gamma_4 (|nx px| +
// |ny py| + |nz pz| + |d|), then one rounding of the product by inv.
Interval distanceInterval(const glm::dvec4& q, double inv, const glm::dvec3& p) {
  const double dist = q.x * p.x + q.y * p.y + q.z * p.z + q.w;
  const double terms =
      std::abs(q.x * p.x) + std::abs(q.y * p.y) + std::abs(q.z * p.z) + std::abs(q.w);
  const double gamma4 = 4 * 0x1p-24 / (1 - 4 * 0x1p-24);
  const double err = gamma4 * terms * (1 + 1e-15);
  return {std::max(0.0, std::abs(dist) - err) * std::abs(inv) * Interval::kDown,
          (std::abs(dist) + err) * std::abs(inv) * Interval::kUp};
}

// The program's eq. 2-3 in float against the same program in double on
// the same float constants and points, on every wedge of the default
// scene: the float result lies in the interval that the float evaluation's
// rounding allows (derived above, per point, for each form of eq. 3), and
// the interval is not vacuous (median width below 1e-4). The double
// program is the double model, wedgeLightIntensity, on the double wedge.
TEST(WedgeProgram, FloatEq3LiesWithinItsDerivedRoundingIntervalOfTheDoubleOne) {
  const pipeline::Scene& scene = testing_support::defaultScene();
  const glm::dvec3 c = scene.lights[0].center;
  const pipeline::TriangleMesh& bunny = scene.objects[0].mesh;
  const auto wedges = pipeline::buildPenumbraWedges(bunny, pipeline::buildEdgeAdjacency(bunny), c,
                                                    scene.lights[0].radius,
                                                    pipeline::wedgeBounds(scene, c), {}, nullptr);
  ASSERT_GT(wedges.size(), 100u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  int points = 0, outside = 0, forms_differ = 0, float_differs = 0;
  std::vector<double> widths;
  double model_gap = 0.0, worst = 0.0;
  for (const pipeline::PenumbraWedge& w : wedges) {
    const shaders::WedgeConstants cf = pipeline::wedgeConstants<float>(w);
    const shaders::WedgeConstantsT<double> cd = promoted(cf);
    const shaders::WedgeConstantsT<double> exact = pipeline::wedgeConstants<double>(w);
    for (int k = 0; k < 20; ++k) {
      const glm::dvec3 m = glm::mix(w.e0, w.e1, unit(rng));
      const glm::dvec3 x = m + 3.0 * unit(rng) * (m - c);
      const glm::dvec3 on_front = x - w.front.distance(x) * w.front.n;
      const glm::dvec3 on_back = x - w.back.distance(x) * w.back.n;
      const glm::vec3 pf(glm::mix(on_front, on_back, unit(rng)));
      const glm::dvec3 p(pf);
      model_gap = std::max(
          model_gap, std::abs(exact.intensity(p, false) - pipeline::wedgeLightIntensity(w, p)));
      const Interval tlf = distanceInterval(cd.planes[0], cd.inv_front_left, p);
      const Interval tlb = distanceInterval(cd.planes[1], cd.inv_back_left, p);
      const Interval trf = distanceInterval(cd.planes[0], cd.inv_front_right, p);
      const Interval trb = distanceInterval(cd.planes[1], cd.inv_back_right, p);
      const Interval tl = distanceInterval(cd.planes[2], cd.inv_left_edge, p);
      const Interval tr = distanceInterval(cd.planes[3], cd.inv_right_edge, p);
      if (std::min({tlf.lo, tlb.lo, trf.lo, trb.lo, tl.lo, tr.lo}) <= 0.0) continue;  // on a plane
      const Interval left = tlf + tlb, right = trf + trb;
      const Interval single = (tr * tlb * right + tl * trb * left) / ((tr + tl) * left * right);
      const Interval three = (tr * (tlb / left) + tl * (trb / right)) / (tr + tl);
      for (const auto& [form, iv] : {std::pair{true, single}, std::pair{false, three}}) {
        const float sf = cf.intensity(pf, form);
        const double sd = cd.intensity(p, form);
        const double lo = std::clamp(iv.lo, 0.0, 1.0), hi = std::clamp(iv.hi, 0.0, 1.0);
        outside += !(sf >= lo && sf <= hi) || !(sd >= lo && sd <= hi);
        float_differs += sf != sd;
        worst = std::max(worst, std::abs(sf - sd));
        widths.push_back(hi - lo);
      }
      forms_differ += cf.intensity(pf, true) != cf.intensity(pf, false);
      ++points;
    }
  }
  EXPECT_GT(points, 2000);
  EXPECT_EQ(outside, 0);
  EXPECT_GT(float_differs, points / 2);  // the float rounding is there to bound
  EXPECT_GT(forms_differ, points / 10);  // and the two forms round differently
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  // Measured: median width 3.7e-5, the largest actual difference 6.6e-7 (a
  // worst-case analysis assumes every rounding aligned; near a plane the
  // distance's cancellation, |terms| / |n . p + d| ~ 100, dominates).
  EXPECT_LT(widths[widths.size() / 2], 1e-4);
  EXPECT_LT(model_gap, 1e-9);
  std::printf(
      "%d points: float vs double %d differ (largest %.3g), the two forms %d; median interval "
      "%.3g\n",
      points, float_differs, worst, forms_differ, widths[widths.size() / 2]);
}

// What leaves wedge02's lit streaks (pixel (71, 146) at 256² on the default
// scene): where the shared side plane of a joint is refused (a sharp
// zig-zag turn, as the light sees it, or a fold), each wedge ends on its
// own plane through the vertex, the light centre and its quad normal, and
// beyond the vertex the two planes leave a gap on the turn's outer side
// that neither wedge covers: an eye ray through the gap leaves the first
// wedge with s part-way and never finishes the interpolation. A point just
// beyond a shared joint's vertex, pushed off the shared plane either way,
// is in one of its two wedges; the same point pushed into a refused joint's
// gap is in neither. Counted: refused_joints (102 of 338 joints on the
// default scene, a ratchet).
TEST(Wedges, RefusedJointsLeaveAGapBetweenTheirOwnSidePlanes) {
  const pipeline::Scene& scene = testing_support::defaultScene();
  const glm::dvec3 c = scene.lights[0].center;
  const pipeline::TriangleMesh& bunny = scene.objects[0].mesh;
  pipeline::WedgeStats st;
  const auto wedges = pipeline::buildPenumbraWedges(bunny, pipeline::buildEdgeAdjacency(bunny), c,
                                                    scene.lights[0].radius,
                                                    pipeline::wedgeBounds(scene, c), {}, &st);
  EXPECT_EQ(st.joints, 338u);
  EXPECT_GT(st.refused_joints, 0u);
  EXPECT_LE(st.refused_joints, 102u);  // a ratchet
  int gaps = 0, shared_covered = 0, shared_tested = 0;
  for (const auto& a : wedges) {
    for (const auto& b : wedges) {
      if (&a == &b || a.e1 != b.e0) continue;
      const glm::dvec3 v = a.e1;
      const glm::dvec3 beyond = v + 0.5 * (v - c);
      const double eps = 1e-3;
      if (a.right_shared && b.left_shared) {
        for (double side : {-1.0, 1.0}) {
          const glm::dvec3 x = beyond + side * eps * a.right.n;
          shared_covered += pipeline::insideWedge(a, x, 0.0) || pipeline::insideWedge(b, x, 0.0);
          ++shared_tested;
        }
      } else if (!a.right_shared && !b.left_shared) {
        // The outer side of the turn: along the sum of the two quad normals.
        const glm::dvec3 out = glm::normalize(a.quad_normal + b.quad_normal);
        const glm::dvec3 x = beyond + eps * out;
        gaps += !pipeline::insideWedge(a, x, 0.0) && !pipeline::insideWedge(b, x, 0.0) &&
                a.right.distance(x) > 0.0 && b.left.distance(x) > 0.0;
      }
    }
  }
  EXPECT_GT(shared_tested, 200);
  // 369 of 372 measured: 3 where more than two wedges meet at the vertex.
  EXPECT_GE(shared_covered, shared_tested * 99 / 100) << shared_covered << " of " << shared_tested;
  EXPECT_GT(gaps, 20) << gaps;
  std::printf("%d of %d shared-joint points covered; %d refused joints with a gap\n",
              shared_covered, shared_tested, gaps);
}

std::vector<float> renderV(const pipeline::Scene& scene,
                           const std::map<std::string, std::string>& set, int size) {
  pipeline::RenderOptions o;
  o.technique = "wedge02";
  o.width = o.height = size;
  o.overrides = set;
  return pipeline::surfaceValues(*pipeline::render(scene, o).visibility[0]).pixels;
}

// V is clamped to [0, 1] by the resolve, so V's range proves nothing; the
// guards' counters do: no fragment value and no LI texel is ever
// non-finite (the program's and the resolve's guards never fire), and on a
// single convex caster (the cylinder: one silhouette loop, no overlapping
// penumbrae to sum past black) no LI texel goes below 0. LI above k (lighter
// than unoccluded) does occur, at most ~10 units there, and is counted.
TEST(WedgeTechnique, NoGuardFiresOnTheIssueScenes) {
  for (const char* name : {"default", "cylinder", "overlap", "acute", "teapots"}) {
    const pipeline::Scene s =
        pipeline::loadScene(testing_support::dataPath(std::string("scenes/") + name + ".json"));
    for (const char* umbra : {"wedges", "hard"}) {
      for (const char* buffer : {"r16", "float32"}) {
        pipeline::RenderResult r;
        const auto v = testing_support::renderTechniqueV(
            s, "wedge02", {{"umbra", umbra}, {"buffer", buffer}}, 64, &r);
        EXPECT_EQ(testing_support::techniqueCounter(r, "non_finite"), 0u) << name;
        EXPECT_EQ(testing_support::techniqueCounter(r, "li_not_finite"), 0u) << name;
        if (std::string(name) == "cylinder") {
          EXPECT_EQ(testing_support::techniqueCounter(r, "li_below_zero"), 0u) << umbra << buffer;
          EXPECT_GT(testing_support::techniqueCounter(r, "li_above_k"), 0u);  // the counter works
        }
        size_t soft = 0;
        for (float x : v)
          soft += x > 0.0f && x < 1.0f;
        EXPECT_GT(soft, 20u) << name << " " << umbra;
      }
    }
  }
}

}  // namespace

namespace {

TEST(WedgeTechnique, SixteenBitBufferIsTheFloatOneUpToRounding) {
  const pipeline::Scene& s = testing_support::defaultScene();
  const auto r16 = renderV(s, {}, 96);
  const auto f32 = renderV(s, {{"buffer", "float32"}}, 96);
  double sum = 0.0, worst = 0.0;
  for (size_t i = 0; i < r16.size(); ++i) {
    const double d = std::abs(static_cast<double>(r16[i]) - f32[i]);
    sum += d;
    worst = std::max(worst, d);
  }
  EXPECT_GT(worst, 0.0);  // the rounding is there
  EXPECT_LT(sum / static_cast<double>(r16.size()), 1.0 / 255.0);
}

TEST(WedgeTechnique, SofterAndCloserToTheReferenceThanHardShadows) {
  const pipeline::Scene s = pipeline::loadScene(testing_support::dataPath("scenes/cylinder.json"));
  pipeline::ReferenceOptions ro;
  ro.samples = 64;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, 96, 96, ro);
  auto rmse = [&](const std::vector<float>& v) {
    return pipeline::compareVisibility(v, ref.visibility, ref.receiver).penumbra.rmse;
  };
  pipeline::RenderOptions o;
  o.technique = "hard-sv";
  o.width = o.height = 96;
  const double hard = rmse(pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels);
  for (const char* umbra : {"wedges", "hard"}) {
    const double wedge = rmse(renderV(s, {{"umbra", umbra}}, 96));
    EXPECT_LT(wedge, 0.6 * hard) << umbra << ": " << wedge << " against " << hard;
  }
}

}  // namespace

namespace {

// Three plates stacked under the light: the eye ray to the ground below
// them crosses three whole wedges, each adding -k to the LI buffer cleared
// to k, so LI = -2k. R16_SINT holds -2k down to k = 16384 (-32768); at
// k = 16385 the third add overflows: saturated it stays -32768 (V = 0, still
// right), wrapped it becomes 32766 (V = 1: the umbra turns lit).
pipeline::Scene stackedPlates() {
  const std::string box = testing_support::dataPath("meshes/box.drc");
  const std::string plane = testing_support::dataPath("meshes/plane.drc");
  std::string objects;
  for (const char* y : {"1.0", "1.5", "2.0"}) {
    objects +=
        R"({"mesh": ")" + box +
        R"(", "receives": false, "transform": {"scale": [0.5, 0.02, 0.5], "translate": [0.0, )" +
        y + R"(, 0.0]}},)";
  }
  return pipeline::parseScene(R"({
    "camera": {"eye": [0.0, 3.0, 6.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
               "fov_y": 40.0, "near": 0.1, "far": 50.0},
    "lights": [{"type": "sphere", "center": [0.0, 4.0, 0.0], "radius": 0.2}],
    "objects": [)" + objects + R"({"mesh": ")" +
                                  plane + R"(", "casts": false}]})",
                              "stacked_plates", "/");
}

struct Probe {
  float v;
  char last_flag;  // the last wedge fragment's blend flag on the LI buffer
  int wedge_fragments;
};

Probe probe(int k, raster::IntegerOverflow overflow, const std::string& buffer = "r16") {
  const pipeline::Scene scene = stackedPlates();
  raster::PixelTrace trace(32, 32);  // the image centre: the ground below the plates
  pipeline::RenderOptions o;
  o.technique = "wedge02";
  o.width = o.height = 64;
  o.overrides = {{"k", std::to_string(k)}, {"buffer", buffer}};
  o.precision.integer_overflow = overflow;
  o.trace = &trace;
  const pipeline::RenderResult r = pipeline::render(scene, o);
  Probe p{pipeline::surfaceValues(*r.visibility[0]).pixels[32 * 64 + 32], '?', 0};
  for (const raster::TracedFragment& f : trace.fragments()) {
    if (f.pass != "penumbra wedges" || f.targets.empty()) continue;
    ++p.wedge_fragments;
    p.last_flag = f.targets[0].flags[0];
  }
  return p;
}

TEST(WedgePrecision, LightIntensityBufferOverflowsExactlyPastMinus32768) {
  using raster::IntegerOverflow;
  for (IntegerOverflow policy : {IntegerOverflow::Saturate, IntegerOverflow::Wrap}) {
    const Probe fits = probe(16384, policy);  // 16384 - 3 * 16384 = -32768
    EXPECT_EQ(fits.wedge_fragments, 3);
    EXPECT_EQ(fits.v, 0.0f);
    EXPECT_EQ(fits.last_flag, ' ');
  }
  const Probe saturated = probe(16385, IntegerOverflow::Saturate);
  EXPECT_EQ(saturated.v, 0.0f);
  EXPECT_EQ(saturated.last_flag, 's');
  const Probe wrapped = probe(16385, IntegerOverflow::Wrap);
  EXPECT_EQ(wrapped.v, 1.0f);  // -32770 wrapped to 32766, clamped to k
  EXPECT_EQ(wrapped.last_flag, 'w');
  // The default k = 255 is far from it.
  EXPECT_EQ(probe(255, IntegerOverflow::Wrap).v, 0.0f);
}

// The 8-bit buffer: k - 3k = -128 fits down to k = 64; at k = 65 the third
// add saturates at -128 or wraps to 126 (V = 126/65 clamped: lit).
TEST(WedgePrecision, EightBitBufferOverflowsExactlyPastMinus128) {
  using raster::IntegerOverflow;
  for (IntegerOverflow policy : {IntegerOverflow::Saturate, IntegerOverflow::Wrap}) {
    const Probe fits = probe(64, policy, "r8");
    EXPECT_EQ(fits.wedge_fragments, 3);
    EXPECT_EQ(fits.v, 0.0f);
    EXPECT_EQ(fits.last_flag, ' ');
  }
  const Probe saturated = probe(65, IntegerOverflow::Saturate, "r8");
  EXPECT_EQ(saturated.v, 0.0f);
  EXPECT_EQ(saturated.last_flag, 's');
  const Probe wrapped = probe(65, IntegerOverflow::Wrap, "r8");
  EXPECT_EQ(wrapped.v, 1.0f);
  EXPECT_EQ(wrapped.last_flag, 'w');
  // k = 128 does not fit the clear.
  EXPECT_THROW(probe(128, IntegerOverflow::Saturate, "r8"), pipeline::InputError);
}

// The 8-bit buffer is the 16-bit one while no partial sum leaves
// [-128, 127]: on the default scene at k = 32 (up to four wedges deep); at
// k = 127 (the most it can clear to) sums past -128 saturate, and pixels of
// the umbra come out lit or the reverse.
TEST(WedgeTechnique, EightBitBufferIsTheSixteenBitOneUntilItOverflows) {
  const pipeline::Scene& s = testing_support::defaultScene();
  auto differing = [&](int k) {
    const std::string ks = std::to_string(k);
    const auto r8 = renderV(s, {{"buffer", "r8"}, {"k", ks}}, 96);
    const auto r16 = renderV(s, {{"buffer", "r16"}, {"k", ks}}, 96);
    size_t n = 0;
    for (size_t i = 0; i < r8.size(); ++i)
      n += r8[i] != r16[i];
    return n;
  };
  EXPECT_EQ(differing(32), 0u);
  EXPECT_GT(differing(127), 50u);
}

}  // namespace

namespace {

// zmax culling is conservative: whole 8x8 blocks behind the receivers are
// rejected before their per-fragment depth tests (which would have failed
// early, unshaded), so it changes no pixel and no shaded count, and the
// fragments it takes are no longer depth-tested one by one.
TEST(WedgeTechnique, ZmaxCullingSkipsBlocksAndChangesNoPixel) {
  const pipeline::Scene& s = testing_support::defaultScene();
  pipeline::RenderResult on_r, off_r;
  const auto on = testing_support::renderTechniqueV(s, "wedge02", {}, 128, &on_r);
  const auto off =
      testing_support::renderTechniqueV(s, "wedge02", {{"zmax_culling", "false"}}, 128, &off_r);
  EXPECT_EQ(on, off);
  uint64_t blocks = 0, hiz = 0, shaded_on = 0, shaded_off = 0, tested_on = 0, tested_off = 0;
  for (const pipeline::PassRecord& p : on_r.passes) {
    blocks += p.counters.blocks_hiz_rejected;
    hiz += p.counters.fragments_hiz;
    shaded_on += p.counters.fragments_shaded;
    tested_on += p.counters.fragments_early_depth;
  }
  for (const pipeline::PassRecord& p : off_r.passes) {
    shaded_off += p.counters.fragments_shaded;
    tested_off += p.counters.fragments_early_depth;
  }
  EXPECT_GT(blocks, 0u);
  EXPECT_EQ(shaded_on, shaded_off);
  EXPECT_GT(hiz, 0u);
  EXPECT_LT(tested_on, tested_off);
}

// The variants the paper discusses each change the image, and only where
// there is a penumbra: the smooth falloff, shared sides evaluated, the side
// planes through the light centre or one per wedge end.
TEST(WedgeTechnique, SideAndFalloffVariantsChangeOnlyThePenumbra) {
  const pipeline::Scene& s = testing_support::defaultScene();
  const auto base = testing_support::renderTechniqueV(s, "wedge02", {}, 96);
  for (const std::map<std::string, std::string>& set :
       std::vector<std::map<std::string, std::string>>{{{"falloff", "smooth"}},
                                                       {{"skip_shared_sides", "false"}},
                                                       {{"sides", "light"}},
                                                       {{"sides", "independent"}}}) {
    const auto v = testing_support::renderTechniqueV(s, "wedge02", set, 96);
    size_t changed = 0, changed_outside = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] == base[i]) continue;
      ++changed;
      // Both fully lit or both fully dark: a change outside every penumbra.
      changed_outside += (base[i] == 1.0f && v[i] == 1.0f) || (base[i] == 0.0f && v[i] == 0.0f);
    }
    EXPECT_GT(changed, 0u) << set.begin()->first;
    EXPECT_EQ(changed_outside, 0u) << set.begin()->first;
  }
}

TEST(WedgeTechnique, NoGuardFiresInDegenerateConfigurations) {
  const auto cases = testing_support::degenerateScenes();
  for (const auto& [what, scene] : cases) {
    for (const char* umbra : {"wedges", "hard"}) {
      for (const char* buffer : {"r16", "float32"}) {
        pipeline::RenderResult r;
        testing_support::renderTechniqueV(scene, "wedge02", {{"umbra", umbra}, {"buffer", buffer}},
                                          48, &r);
        EXPECT_EQ(testing_support::techniqueCounter(r, "non_finite"), 0u)
            << what << ", " << umbra << ", " << buffer;
        EXPECT_EQ(testing_support::techniqueCounter(r, "li_not_finite"), 0u)
            << what << ", " << umbra << ", " << buffer;
      }
    }
  }
}

// The acute scene's 8-degree apex: seen from the light its turn is split
// over the short edges of the prism's thickness, so at 100 degrees two
// joints qualify; two extra wedges each lower the penumbra error there.
TEST(WedgeTechnique, ExtraWedgesAtAcuteVerticesLowerTheError) {
  const pipeline::Scene s = pipeline::loadScene(testing_support::dataPath("scenes/acute.json"));
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, 96, 96, ro);
  auto rmse = [&](const std::map<std::string, std::string>& set) {
    const auto v = renderV(s, set, 96);
    for (float x : v)
      EXPECT_TRUE(std::isfinite(x) && x >= 0.0f && x <= 1.0f);
    return pipeline::compareVisibility(v, ref.visibility, ref.receiver).penumbra.rmse;
  };
  const double plain = rmse({});
  const double extra = rmse({{"acute_wedges", "2"}, {"acute_degrees", "100"}});
  EXPECT_LT(extra, 0.95 * plain) << extra << " vs " << plain;
  // Many wedges at every joint stay finite and in range.
  rmse({{"acute_wedges", "16"}, {"acute_degrees", "179"}});
}

// The eye inside the penumbra wedge of a plate's edge, looking at the
// ground's penumbra beyond it: the wedge has no front face in front of the
// receivers. wedge02 draws it by its back faces (entered through the front
// plane, as the LI buffer's start assumes), ssv03 draws that half with its
// program testing the half's planes; without either, the edge's penumbra is
// lost (hard-sv's error).
TEST(SoftTechniques, EyeInsideAWedge) {
  const pipeline::Scene scene = pipeline::parseScene(
      R"({"camera": {"eye": [0.6, 0.6, 0.0], "target": [1.6, 0.0, 0.3], "up": [0.0, 1.0, 0.0],
                     "fov_y": 70.0, "near": 0.05, "far": 50.0},
          "lights": [{"type": "sphere", "center": [0.0, 3.0, 0.0], "radius": 0.5}],
          "objects": [{"mesh": ")" +
          testing_support::dataPath("meshes/box.drc") +
          R"(", "receives": false, "transform": {"scale": [0.5, 0.02, 0.5], "translate": [0, 1.0, 0]}},
                      {"mesh": ")" +
          testing_support::dataPath("meshes/plane.drc") + R"(", "casts": false}]})",
      "eye_in_wedge", "/");
  pipeline::ReferenceOptions ro;
  ro.samples = 64;
  const pipeline::Reference ref = pipeline::computeReference(scene, 0, 64, 64, ro);
  auto error = [&](const char* technique, const std::map<std::string, std::string>& set,
                   uint64_t* eye_inside = nullptr) {
    pipeline::RenderOptions o;
    o.technique = technique;
    o.width = o.height = 64;
    o.overrides = set;
    const pipeline::RenderResult r = pipeline::render(scene, o);
    for (const pipeline::PassRecord& p : r.passes)
      for (const auto& [n, v] : p.technique_counters)
        if (eye_inside != nullptr && n.find("eye_inside") != std::string::npos) *eye_inside += v;
    return pipeline::compareVisibility(pipeline::surfaceValues(*r.visibility[0]).pixels,
                                       ref.visibility, ref.receiver)
        .penumbra.rmse;
  };
  const double hard = error("hard-sv", {});
  ASSERT_GT(hard, 0.1);
  for (const char* umbra : {"wedges", "hard"}) {
    uint64_t inside = 0;
    EXPECT_LT(error("wedge02", {{"umbra", umbra}}, &inside), 0.3 * hard) << umbra;
    EXPECT_EQ(inside, 1u) << umbra;
  }
  uint64_t inside = 0;
  EXPECT_LT(error("ssv03", {}, &inside), 0.1 * hard);
  EXPECT_EQ(inside, 1u);
}

}  // namespace
