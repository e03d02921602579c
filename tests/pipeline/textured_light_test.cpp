// Textured rect lights: the emission-weighted edge term (hand values on
// two-texel lights, the area term for a uniform image, brute force over
// random textures, the algorithm's identity weighted by emission), the
// split light's parts, the paper's 4D coverage table and its lookup, the
// reference's weighted samples, ssv03 and accum against the textured
// reference, and the scene loader's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include <glm/geometric.hpp>

#include "pipeline/frame/render.hpp"
#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/ssv03/coverage_tables.hpp"
#include "shaders_cpp/ssv03/soft_shadow_volume.hpp"
#include "shaders_cpp/ssv03/textured_coverage.hpp"
#include "tests/pipeline/segment_triangle.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using glm::dvec2;
using glm::dvec3;
using Grid = shaders::EmissionGrid<double>;

// A rect light whose emission is `w` x `h` grey texels (row 0 the top).
pipeline::Light greyLight(int w, int h, const std::vector<float>& grey) {
  pipeline::Light l;
  l.type = pipeline::LightType::Rect;
  l.half_u = dvec3(0.5, 0, 0);
  l.half_v = dvec3(0, 0.5, 0);
  pipeline::ImageRGBA img;
  img.path = "test.png";
  img.width = w;
  img.height = h;
  for (float g : grey)
    img.rgba.insert(img.rgba.end(), {g, g, g, 1.0f});
  l.emission.push_back(img);
  return l;
}

Grid randomGrid(std::mt19937& rng, int w, int h, double dark_share = 0.0) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> grey(static_cast<size_t>(w) * h);
  for (float& g : grey) {
    const float a = u(rng), b = u(rng);  // drawn in order
    g = a < dark_share ? 0.0f : b;
  }
  grey[0] = 1.0f;  // never black everywhere
  return pipeline::emissionGrid(greyLight(w, h, grey));
}

// Whether q lies in the minor sector between the rays through a and b and
// beyond the segment a b (as emissionBeyondSegment's region).
bool beyond(dvec2 a, dvec2 b, const dvec2& q) {
  if (shaders::cross2(a, b) < 0.0) std::swap(a, b);
  if (shaders::cross2(a, q) < 0.0 || shaders::cross2(q, b) < 0.0) return false;
  return shaders::cross2(b - a, q - a) < 0.0;  // the centre's side has cross > 0
}

double bruteForce(const Grid& g, const dvec2& a, const dvec2& b, int n) {
  double sum = 0.0;
  const double cell = 2.0 / n;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const dvec2 q(-1.0 + (i + 0.5) * cell, -1.0 + (j + 0.5) * cell);
      if (beyond(a, b, q)) sum += pipeline::emissionDensity(g, q) * cell * cell;
    }
  }
  return sum;
}

TEST(TexturedCoverage, HandValuesOnTwoTexelLights) {
  // Left texel black, right white: density 1/2 on x > 0 (area 2).
  const Grid right = pipeline::emissionGrid(greyLight(2, 1, {0.0f, 1.0f}));
  EXPECT_EQ(right.cell(0, 0), 0.0);
  EXPECT_EQ(right.cell(1, 0), 0.5);
  // The edge x = 1/2 from y = -1 to 1: beyond it [1/2, 1] x [-1, 1], half the light.
  EXPECT_EQ(shaders::emissionBeyondSegment(right, dvec2(0.5, -1), dvec2(0.5, 1)), 0.5);
  EXPECT_EQ(shaders::emissionBeyondSegment(right, dvec2(0.5, 1), dvec2(0.5, -1)), 0.5);
  EXPECT_EQ(shaders::emissionBeyondSegment(right, dvec2(-0.5, -1), dvec2(-0.5, 1)), 0.0);
  // The area term of the same edge is a quarter: the texture doubles it.
  shaders::ProjectedEdge<double> e;
  e.visible = true;
  e.p0 = dvec2(0.5, -1);
  e.p1 = dvec2(0.5, 1);
  EXPECT_EQ(shaders::squareBeyondFraction(e), 0.25);
  // The triangle's worth: the edge from (1/2, 0) to (0, 1/2): beyond it,
  // inside the first quadrant, 1 - 1/8 of the unit quadrant, all of it on
  // the white half: 7/8 x 1/2.
  EXPECT_DOUBLE_EQ(shaders::emissionBeyondSegment(right, dvec2(0.5, 0), dvec2(0, 0.5)), 0.4375);
  // Top texel white (the image's row 0 is t = +1): only y > 0 emits.
  const Grid top = pipeline::emissionGrid(greyLight(1, 2, {1.0f, 0.0f}));
  EXPECT_EQ(shaders::emissionBeyondSegment(top, dvec2(1, 0.5), dvec2(-1, 0.5)), 0.5);
  EXPECT_EQ(shaders::emissionBeyondSegment(top, dvec2(1, -0.5), dvec2(-1, -0.5)), 0.0);
  // A radial edge covers nothing.
  EXPECT_EQ(shaders::emissionBeyondSegment(right, dvec2(0, 0), dvec2(1, 1)), 0.0);
}

TEST(TexturedCoverage, UniformEmissionIsTheAreaTerm) {
  const Grid uniform = pipeline::emissionGrid(greyLight(3, 5, std::vector<float>(15, 0.7f)));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    shaders::ProjectedEdge<double> e;
    e.visible = true;
    const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
    e.p0 = dvec2(x0, y0);
    e.p1 = dvec2(x1, y1);
    EXPECT_NEAR(shaders::texturedSquareBeyondFraction(uniform, e), shaders::squareBeyondFraction(e),
                1e-14)
        << k;
  }
}

TEST(TexturedCoverage, MatchesBruteForceOverRandomTextures) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 3; ++t) {
    const Grid g = randomGrid(rng, 7 - 2 * t, 5 + t, 0.3);
    for (int k = 0; k < 20; ++k) {
      const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
      const dvec2 a(x0, y0), b(x1, y1);
      const double exact = shaders::emissionBeyondSegment(g, a, b);
      // 600^2 cell centres: the boundary's cells are off by at most half of
      // their emission, about 4 edges x 600 cells x (2/600)^2 x max density.
      EXPECT_NEAR(exact, bruteForce(g, a, b, 600), 2e-2) << t << " " << k;
      // In float, as the fragment program runs it.
      const shaders::EmissionGrid<float> gf = pipeline::toFloat(g);
      EXPECT_NEAR(shaders::emissionBeyondSegment(gf, glm::vec2(a), glm::vec2(b)), exact, 2e-5);
    }
  }
}

// [c visible] - sum(outer terms) + sum(inner terms) is the emission-weighted
// visible share of a convex occluder, as for the untextured light.
TEST(TexturedCoverage, HardVisibilityMinusSignedTermsIsTheEmittedVisibleShare) {
  const dvec3 q[4] = {dvec3(-0.4, 2, -0.3), dvec3(0.5, 2, -0.2), dvec3(0.3, 2.1, 0.4),
                      dvec3(-0.3, 1.9, 0.3)};
  const dvec3 c(0.1, 4.0, 0.0), hu(0.5, 0, 0), hv(0, 0, 0.4);
  std::mt19937 rng(5);
  const Grid g = randomGrid(rng, 6, 4, 0.3);
  auto hiddenBy = [&](const dvec3& a, const dvec3& b) {
    return testing_support::segmentMeetsTriangle(a, b, q[0], q[2], q[1]) ||
           testing_support::segmentMeetsTriangle(a, b, q[0], q[3], q[2]);
  };
  // The quad's outline seen from above (from c), each edge's volume normal out.
  const int order[4] = {0, 3, 2, 1};
  for (int i = -8; i <= 8; ++i) {
    const double x = 0.2 * i;
    const dvec3 p(x, 0.0, 0.3 * x);
    double v = hiddenBy(p, c) ? 0.0 : 1.0;
    for (int k = 0; k < 4; ++k) {
      const dvec3 e0 = q[order[k]], e1 = q[order[(k + 1) % 4]];
      const dvec3 n = glm::cross(e0 - e1, e0 - c);
      const double term = shaders::texturedSquareBeyondFraction(
          g, shaders::projectToRectLight(p, c, glm::normalize(hu), glm::normalize(hv), 0.5, 0.4, e0,
                                         e1));
      v += glm::dot(n, p - e0) <= 0.0 ? term : -term;
    }
    double lit = 0.0, total = 0.0;
    constexpr int kN = 300;
    for (int jj = 0; jj < kN; ++jj) {
      for (int ii = 0; ii < kN; ++ii) {
        const dvec2 st(-1.0 + (ii + 0.5) * 2.0 / kN, -1.0 + (jj + 0.5) * 2.0 / kN);
        const double w = pipeline::emissionDensity(g, st);
        total += w;
        if (w > 0.0 && !hiddenBy(p, c + st.x * hu + st.y * hv)) lit += w;
      }
    }
    EXPECT_NEAR(v, lit / total, 1e-2) << "x = " << x;
  }
}

TEST(LightEmission, SplitPartsShareTheEmissionAndSkipTheDark) {
  std::mt19937 rng(7);
  std::vector<float> grey(16 * 16, 0.0f);
  std::uniform_real_distribution<float> u(0.1f, 1.0f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      grey[y * 16 + x] = x <= 4 || x >= 11 ? u(rng) : 0.0f;  // dark columns 5-10
  const Grid g = pipeline::emissionGrid(greyLight(16, 16, grey));
  constexpr int n = 3;
  double shares = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      double share = -1.0;
      const Grid part = pipeline::emissionSubGrid(g, (2.0 * i - n) / n, (2.0 * i + 2 - n) / n,
                                                  (2.0 * j - n) / n, (2.0 * j + 2 - n) / n, share);
      shares += share;
      // The middle third s in [-1/3, 1/3] lies within the dark columns' [-3/8, 3/8].
      if (i == 1) {
        EXPECT_EQ(share, 0.0) << i << " " << j;
        continue;
      }
      EXPECT_GT(share, 0.0);
      // Boundaries: the texel edges inside the part (16 / 3 columns) and its ends.
      EXPECT_EQ(part.xs.front(), -1.0);
      EXPECT_EQ(part.xs.back(), 1.0);
      EXPECT_EQ(part.columns, 6);
      double integral = 0.0;
      for (int r = 0; r < part.rows; ++r)
        integral += part.prefix[static_cast<size_t>(r) * (part.columns + 1) + part.columns] *
                    (part.ys[r + 1] - part.ys[r]);
      EXPECT_NEAR(integral, 1.0, 1e-12);
      // The whole square beyond a far edge: all of the part's emission on that side.
      EXPECT_NEAR(shaders::emissionBeyondSegment(part, dvec2(1e-9, -1), dvec2(1e-9, 1)) +
                      shaders::emissionBeyondSegment(part, dvec2(-1e-9, 1), dvec2(-1e-9, -1)),
                  1.0, 1e-6);
    }
  }
  EXPECT_NEAR(shares, 1.0, 1e-12);
}

// The region's emission by polygon clipping, sharing no code with the
// Green's-theorem walk that builds the table: the light square cut by the
// sector's two rays and the segment's line (Sutherland-Hodgman), then by
// each cell, the shoelace area of each piece times the cell's density.
using Polygon = std::vector<dvec2>;

Polygon clipHalfPlane(const Polygon& poly, const dvec2& p,
                      const dvec2& d) {  // keep cross(d, q-p) >= 0
  Polygon out;
  for (size_t k = 0; k < poly.size(); ++k) {
    const dvec2 &u = poly[k], &v = poly[(k + 1) % poly.size()];
    const double su = shaders::cross2(d, u - p), sv = shaders::cross2(d, v - p);
    if (su >= 0.0) out.push_back(u);
    if ((su >= 0.0) != (sv >= 0.0)) out.push_back(u + (su / (su - sv)) * (v - u));
  }
  return out;
}

double shoelace(const Polygon& poly) {
  double twice = 0.0;
  for (size_t k = 0; k < poly.size(); ++k)
    twice += shaders::cross2(poly[k], poly[(k + 1) % poly.size()]);
  return 0.5 * twice;
}

double clippedEmission(const Grid& g, dvec2 a, dvec2 b) {
  if (shaders::cross2(a, b) < 0.0) std::swap(a, b);
  Polygon region = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  region = clipHalfPlane(region, dvec2(0.0), a);   // left of the ray through a
  region = clipHalfPlane(region, dvec2(0.0), -b);  // right of the ray through b
  region = clipHalfPlane(region, a, a - b);        // beyond the segment, away from the centre
  double sum = 0.0;
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.columns; ++i) {
      Polygon piece = region;
      piece = clipHalfPlane(piece, {g.xs[i], 0.0}, {0.0, -1.0});
      piece = clipHalfPlane(piece, {g.xs[i + 1], 0.0}, {0.0, 1.0});
      piece = clipHalfPlane(piece, {0.0, g.ys[j]}, {1.0, 0.0});
      piece = clipHalfPlane(piece, {0.0, g.ys[j + 1]}, {-1.0, 0.0});
      if (piece.size() >= 3) sum += g.cell(i, j) * shoelace(piece);
    }
  }
  return sum;
}

// Each lattice entry of the 32^4 table is the region's emission rounded to
// a byte: checked against the clipped polygons above (not against the
// function that built the table), within half a byte step. Pairs whose ends
// line up with the centre (no minor sector) are skipped and counted.
TEST(CoverageTable4D, LatticeEntriesAreTheClippedRegionsEmissionRounded) {
  std::mt19937 rng(13);
  const Grid g = randomGrid(rng, 5, 4, 0.2);
  const raster::ColorSurface table = pipeline::coverageTable4D(g);
  ASSERT_EQ(table.width(), 1024);
  ASSERT_EQ(table.format(), raster::ColorFormat::R8_UNORM);
  const raster::Texture tex = raster::Texture::rectangle(table);
  const raster::PrecisionModel model;
  std::uniform_int_distribution<int> lattice(0, 31);
  int checked = 0, covering = 0;
  for (int k = 0; k < 300; ++k) {
    int i[4];
    for (int& v : i)
      v = lattice(rng);
    const dvec2 p0(pipeline::coverageLatticeCoordinate(i[0]),
                   pipeline::coverageLatticeCoordinate(i[1]));
    const dvec2 p1(pipeline::coverageLatticeCoordinate(i[2]),
                   pipeline::coverageLatticeCoordinate(i[3]));
    const uint8_t byte = table.row(i[1] * 32 + i[3])[i[0] * 32 + i[2]];
    EXPECT_EQ(byte, table.row(i[3] * 32 + i[1])[i[2] * 32 + i[0]]) << "symmetric";
    // At lattice points the bilinear weights are 0: the byte itself.
    EXPECT_EQ(shaders::coverage4DLookup(tex, model, glm::vec2(p0), glm::vec2(p1)), byte / 255.0f)
        << k;
    if (shaders::cross2(p0, p1) == 0.0) continue;
    ++checked;
    covering += byte >= 8;
    EXPECT_NEAR(byte / 255.0, clippedEmission(g, p0, p1), 0.5 / 255.0 + 1e-9) << k;
  }
  EXPECT_GT(checked, 280);
  EXPECT_GT(covering, 100);  // regions with real emission, not only empty ones
  // The edge along the light's border covers nothing.
  EXPECT_EQ(table.row(0)[31], 0);  // p0 = (-1, -1), p1 = (1, -1)
}

// The scene of the reference test: a ground at z = 0, a rect light at z = 5
// (the emission's left texel over x < 0), and a caster just below the light
// over x < 0, so every ground point sees only (most of) the light's x > 0 half.
std::string halfShadowScene(const std::string& dir, const std::vector<uint8_t>& texels,
                            bool rgb = false) {
  pipeline::TriangleMesh ground, plate;
  ground.positions = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}};
  ground.triangles = {{0, 1, 2}, {0, 2, 3}};
  plate.positions = {{-3, -3, 4.9f}, {0, -3, 4.9f}, {0, 3, 4.9f}, {-3, 3, 4.9f}};
  plate.triangles = {{0, 1, 2}, {0, 2, 3}};  // facing the light: its outline is the silhouette
  pipeline::writeDracoMesh(dir + "/ground.drc", ground);
  pipeline::writeDracoMesh(dir + "/plate.drc", plate);
  pipeline::writePng(dir + "/emission.png", pipeline::Image8{2, 1, rgb ? 3 : 1, texels});
  testing_support::writeText(dir + "/s.json", std::string(R"({
    "resolution": [24, 24],
    "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
    "lights": [{"type": "rect", "center": [0, 0, 5], "half_u": [0.5, 0, 0], "half_v": [0, 0.5, 0],
                "emission": "emission.png")") + (rgb ? R"(, "emission_channels": "rgb")" : "") +
                                                  R"(}],
    "objects": [{"mesh": "ground.drc", "casts": false},
                {"mesh": "plate.drc", "receives": false}]
  })");
  return dir + "/s.json";
}

TEST(TexturedLight, ReferenceWeighsEachSampleByItsTexel) {
  const std::string dir = testing_support::scratchDir();
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  for (const bool right_lit : {true, false}) {
    const pipeline::Scene s = pipeline::loadScene(halfShadowScene(
        dir, right_lit ? std::vector<uint8_t>{0, 255} : std::vector<uint8_t>{255, 0}));
    const pipeline::Reference ref = pipeline::computeReference(s, 0, 24, 24, ro);
    pipeline::Scene plain = s;
    plain.lights[0].emission.clear();
    const pipeline::Reference half = pipeline::computeReference(plain, 0, 24, 24, ro);
    size_t receivers = 0;
    for (size_t i = 0; i < ref.visibility.size(); ++i) {
      if (!ref.receiver[i]) continue;
      ++receivers;
      // The plate hides light points with x < -x0 / 49 from ground point
      // x0 (|x0| < 1.25 in view): at most 0.4 of the white half's first
      // sample column, whose 16 jittered samples can all fall there (1/8).
      if (right_lit) {
        EXPECT_GT(ref.visibility[i], 0.87f) << i;
      } else {
        EXPECT_LT(ref.visibility[i], 0.13f) << i;
      }
      EXPECT_NEAR(half.visibility[i], 0.5f, 0.06f) << i;
    }
    EXPECT_EQ(receivers, 24u * 24u);
  }
}

// An RGB emission is one light per channel that emits, each weighed by its
// channel: a red left texel and a blue right one under the plate over
// x < 0 leave the red light hidden and the blue one seen, in the reference
// and in ssv03, and the lights keep the image's luminance.
TEST(TexturedLight, RgbEmissionIsOneLightPerChannel) {
  const std::string dir = testing_support::scratchDir();
  const pipeline::Scene s = pipeline::loadScene(halfShadowScene(dir, {255, 0, 0, 0, 0, 255}, true));
  ASSERT_EQ(s.lights.size(), 2u);  // no green anywhere: no green light
  EXPECT_EQ(s.lights[0].emission_channel, 0);
  EXPECT_EQ(s.lights[1].emission_channel, 2);
  // colour = color x the channel's mean over the mean luminance: 0.5 / (0.2848 / 2).
  EXPECT_DOUBLE_EQ(s.lights[0].color.r, 1.0 / (0.2126 + 0.0722));
  EXPECT_EQ(s.lights[0].color.g, 0.0);
  EXPECT_EQ(s.lights[0].color.b, 0.0);
  EXPECT_DOUBLE_EQ(s.lights[1].color.b, 1.0 / (0.2126 + 0.0722));
  EXPECT_DOUBLE_EQ(0.2126 * s.lights[0].color.r + 0.0722 * s.lights[1].color.b, 1.0);
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  const pipeline::Reference red = pipeline::computeReference(s, 0, 24, 24, ro);
  const pipeline::Reference blue = pipeline::computeReference(s, 1, 24, 24, ro);
  pipeline::RenderOptions o;
  o.technique = "ssv03";
  o.width = o.height = 24;
  for (const char* program : {"analytic", "lut"}) {
    o.overrides = {{"program", program}};
    const pipeline::RenderResult r = pipeline::render(s, o);
    ASSERT_EQ(r.visibility.size(), 2u);
    const std::vector<float> ssv_red = pipeline::surfaceValues(*r.visibility[0]).pixels;
    const std::vector<float> ssv_blue = pipeline::surfaceValues(*r.visibility[1]).pixels;
    size_t astray = 0;
    for (size_t i = 0; i < red.visibility.size(); ++i) {
      EXPECT_LT(red.visibility[i], 0.13f) << i;
      EXPECT_GT(blue.visibility[i], 0.87f) << i;
      astray += !(ssv_red[i] < 0.13f && ssv_blue[i] > 0.87f);
    }
    // Found, not fixed: the caster's edge projects through the light's
    // centre, where the term jumps from ~0 to ~1/2; the 4D lookup snaps p0
    // to the 31-step lattice (no lattice point at 0), so the term flips a
    // snap away from where the hard shadow from the centre flips.
    if (std::string(program) == "analytic") {
      EXPECT_EQ(astray, 0u);
    } else {
      EXPECT_LE(astray, 144u) << astray;  // of 576: a ratchet
    }
  }
  // The key's checks.
  auto error = [&](const std::string& extra) {
    std::string text = testing_support::readText(dir + "/s.json");
    text.replace(text.find(R"(, "emission_channels": "rgb")"), 28, extra);
    try {
      pipeline::parseScene(text, "s.json", dir);
    } catch (const pipeline::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error(R"(, "emission_channels": "hsv")"),
            "s.json: lights[0].emission_channels: 'hsv' is neither 'luminance' nor 'rgb'");
  EXPECT_EQ(error(""), "(no error)");
}

using testing_support::renderTechniqueV;
using testing_support::techniqueCounter;

// Against the textured reference every variant is closer with the texture
// than the same variant ignoring it (at 64^2 the overlap's sum dominates
// ssv03's error; the texture still takes a third off).
TEST(TexturedLight, Ssv03AndAccumFollowTheTexturedReference) {
  const pipeline::Scene s = pipeline::loadScene(testing_support::dataPath("scenes/textured.json"));
  pipeline::Scene plain = s;
  plain.lights[0].emission.clear();
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  constexpr int kSize = 64;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, kSize, kSize, ro);
  auto rmse = [](const std::vector<float>& v, const pipeline::Reference& r) {
    return pipeline::compareVisibility(v, r.visibility, r.receiver).penumbra.rmse;
  };
  const std::vector<std::pair<std::string, std::map<std::string, std::string>>> variants = {
      {"ssv03", {}},
      {"ssv03", {{"program", "lut"}}},
      {"ssv03", {{"split", "2"}}},
      {"accum", {{"samples", "64"}}}};
  for (const auto& [technique, set] : variants) {
    pipeline::RenderResult r;
    const std::vector<float> v = renderTechniqueV(s, technique, set, kSize, &r);
    for (float x : v)
      ASSERT_TRUE(std::isfinite(x) && x >= 0.0f && x <= 1.0f) << technique;
    const double e = rmse(v, ref),
                 e_ignoring = rmse(renderTechniqueV(plain, technique, set, kSize), ref);
    EXPECT_LT(e, 0.75 * e_ignoring)
        << technique << " " << set.size() << ": " << e << " vs " << e_ignoring;
    if (technique == "accum") {  // the dark middle's samples are not drawn
      EXPECT_GT(techniqueCounter(r, "dark_samples_skipped"), 16u);
      EXPECT_LT(techniqueCounter(r, "dark_samples_skipped"), 32u);
    }
  }
  // Splitting 3 x 3: the middle column of parts lies on the dark texels.
  pipeline::RenderResult r3;
  const double e3 = rmse(renderTechniqueV(s, "ssv03", {{"split", "3"}}, kSize, &r3), ref);
  EXPECT_EQ(techniqueCounter(r3, "dark_split_lights_skipped"), 3u);
  EXPECT_LT(e3, rmse(renderTechniqueV(s, "ssv03", {}, kSize), ref));
}

TEST(TexturedLight, StatsSayWhichTechniquesFollowTheEmission) {
  const pipeline::Scene s = pipeline::loadScene(testing_support::dataPath("scenes/textured.json"));
  for (const auto& [technique, says] :
       std::vector<std::pair<std::string, std::string>>{{"ssv03", "weighted"},
                                                        {"accum", "weighted"},
                                                        {"hard-sv", "ignored"},
                                                        {"wedge02", "ignored"}}) {
    pipeline::RenderOptions o;
    o.technique = technique;
    o.width = o.height = 16;
    EXPECT_EQ(pipeline::renderStats(s, pipeline::render(s, o))["light_emission"],
              nlohmann::json({says}))
        << technique;
  }
}

// An animated light: the scene's "frame" or loadScene's override picks the
// image; past the end is an error naming the light and the length; the RGB
// channel lights take their tint from the frame in use.
TEST(AnimatedLight, TheFramePicksTheEmissionImage) {
  const std::string path = testing_support::dataPath("scenes/animated.json");
  const pipeline::Scene s0 = pipeline::loadScene(path);
  EXPECT_EQ(s0.frame, 0);
  EXPECT_EQ(s0.lights[0].frame, 0);
  const pipeline::Scene s2 = pipeline::loadScene(path, 2);
  EXPECT_EQ(s2.frame, 2);
  EXPECT_EQ(s2.lights[0].frame, 2);
  EXPECT_NE(s2.lights[0].emissionImage().path.find("animated_emission_2.png"), std::string::npos);
  // The band over columns 8-11 of 16: the grid's mass moved there.
  const shaders::EmissionGrid<double> g = pipeline::emissionGrid(s2.lights[0]);
  EXPECT_GT(g.cell(9, 5), 5.0 * g.cell(1, 5));
  auto error = [&](const std::string& text, std::optional<int> frame) {
    try {
      pipeline::parseScene(text, "a.json", testing_support::dataPath("scenes"), frame);
    } catch (const pipeline::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string text = testing_support::readText(path);
  EXPECT_EQ(error(text, 4),
            "a.json: frame 4 (--frame): lights[0]: the emission sequence has 4 frames (0-3)");
  try {  // where the frame came from, named as the caller says
    pipeline::loadScene(path, 6, "golden case x: frame");
    ADD_FAILURE() << "frame 6 accepted";
  } catch (const pipeline::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 6 (golden case x: frame): lights[0]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(error(text, 3), "(no error)");
  text.replace(text.find(R"("frame": 0)"), 10, R"("frame": 9)");
  EXPECT_EQ(error(text, std::nullopt),
            "a.json: lights[0].emission: frame 9: the emission sequence has 4 frames (0-3)");
  // A single image is every frame's.
  const pipeline::Scene textured =
      pipeline::loadScene(testing_support::dataPath("scenes/textured.json"), 9);
  EXPECT_EQ(textured.lights[0].frame, 0);
  // The tint of the channel lights: the warm and cool strips of
  // textured_emission.png, then a grey frame (each channel's mean over the
  // mean luminance: 1).
  std::string rgb =
      testing_support::readText(testing_support::dataPath("scenes/textured_rgb.json"));
  rgb.replace(rgb.find(R"("textured_emission.png")"), 23,
              R"(["textured_emission.png", "animated_emission_0.png"])");
  const pipeline::Scene warm =
      pipeline::parseScene(rgb, "b.json", testing_support::dataPath("scenes"), 0);
  const pipeline::Scene grey =
      pipeline::parseScene(rgb, "b.json", testing_support::dataPath("scenes"), 1);
  ASSERT_EQ(grey.lights.size(), 3u);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(grey.lights[c].color[c], 1.0, 1e-12) << c;
  EXPECT_GT(std::abs(warm.lights[0].color.r - 1.0), 0.03);  // 1.0402: the warm strip
}

// Each frame's V follows that frame's reference (ssv03 rebuilds its 4D
// table from the frame's emission, a pass of its own); the frames differ.
TEST(AnimatedLight, Ssv03AndAccumFollowEachFramesReference) {
  const std::string path = testing_support::dataPath("scenes/animated.json");
  constexpr int kSize = 48;
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  std::vector<std::vector<float>> ssv_frames;
  for (int frame : {0, 3}) {
    const pipeline::Scene s = pipeline::loadScene(path, frame);
    const pipeline::Reference ref = pipeline::computeReference(s, 0, kSize, kSize, ro);
    const pipeline::Reference other =
        pipeline::computeReference(pipeline::loadScene(path, 3 - frame), 0, kSize, kSize, ro);
    EXPECT_NE(ref.key, other.key);
    for (const auto& [technique, set] :
         std::vector<std::pair<std::string, std::map<std::string, std::string>>>{
             {"ssv03", {}}, {"accum", {{"samples", "64"}}}}) {
      pipeline::RenderResult r;
      const std::vector<float> v = renderTechniqueV(s, technique, set, kSize, &r);
      const double own = pipeline::compareVisibility(v, ref.visibility, ref.receiver).penumbra.rmse;
      const double wrong =
          pipeline::compareVisibility(v, other.visibility, other.receiver).penumbra.rmse;
      EXPECT_LT(own, 0.6 * wrong) << technique << " frame " << frame << ": " << own << " vs "
                                  << wrong;
      if (technique == "ssv03") {
        ssv_frames.push_back(v);
        EXPECT_EQ(techniqueCounter(r, "frame"), static_cast<uint64_t>(frame));
        size_t tables = 0;
        for (const pipeline::PassRecord& p : r.passes)
          tables += p.name == "4D coverage table";
        EXPECT_EQ(tables, 1u);
      }
    }
  }
  EXPECT_NE(ssv_frames[0], ssv_frames[1]);
}

TEST(TexturedLight, SceneLoaderRejectsEmissionItCannotUse) {
  const std::string dir = testing_support::scratchDir();
  pipeline::writePng(dir + "/black.png", pipeline::Image8{2, 2, 1, {0, 0, 0, 0}});
  pipeline::writePng(dir + "/grey.png", pipeline::Image8{1, 1, 1, {128}});
  pipeline::writeExr(dir + "/negative.exr", pipeline::ImageF{2, 1, 3, {1, 1, 1, 1, -0.5f, 1}});
  pipeline::TriangleMesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}};
  quad.triangles = {{0, 1, 2}};
  pipeline::writeDracoMesh(dir + "/t.drc", quad);
  auto error = [&](const std::string& light) {
    testing_support::writeText(
        dir + "/s.json", R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "lights": [)" +
                             light + R"(], "objects": [{"mesh": "t.drc"}]})");
    try {
      pipeline::loadScene(dir + "/s.json");
    } catch (const pipeline::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string rect =
      R"("type": "rect", "center": [0, 0, 5], "half_u": [1, 0, 0], "half_v": [0, 1, 0])";
  EXPECT_EQ(
      error(R"({"type": "sphere", "center": [0, 0, 5], "radius": 1, "emission": "grey.png"})"),
      dir +
          "/s.json: lights[0].emission: an emission texture needs a rect light with an area "
          "(its texels map to the rectangle)");
  EXPECT_NE(
      error("{" + rect + R"(, "emission": "black.png"})").find("black.png is black everywhere"),
      std::string::npos);
  EXPECT_NE(error("{" + rect + R"(, "emission": ["grey.png", "negative.exr"]})")
                .find("negative.exr: texel (1, 0) is negative or not finite"),
            std::string::npos);
  EXPECT_EQ(error("{" + rect + R"(, "emission": "grey.png"})"), "(no error)");
}

}  // namespace
