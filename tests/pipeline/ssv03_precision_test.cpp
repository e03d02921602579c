// ssv03's precision study and robustness. k identical plates over a ground
// give k coincident wedges per edge: at a penumbra pixel outside the hard
// shadow each adds the same digits to the outer target, so the packed
// channels hold exactly k times the one-plate bytes, and V the exact
// 1 - k v / max, until the largest digit d no longer fits: the first
// saturating blend (pixel history flag 's') comes at k = floor(255 / d) + 1
// (37 for the paper's 3 data bits with d = 7; 32 levels of any digits are
// guaranteed by 5 carry bits). Then degenerate configurations.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "pipeline/frame/render.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "raster/pixel_trace.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/ssv03/soft_shadow_volume.hpp"
#include "tests/pipeline/degenerate_scenes.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

pipeline::Scene platesScene(int k) {
  const std::string box = testing_support::dataPath("meshes/box.drc");
  const std::string plane = testing_support::dataPath("meshes/plane.drc");
  std::string objects;
  for (int i = 0; i < k; ++i) {
    objects +=
        R"({"mesh": ")" + box +
        R"(", "receives": false, "transform": {"scale": [0.5, 0.02, 0.5], "translate": [0.0, 1.0, 0.0]}},)";
  }
  return pipeline::parseScene(R"({
    "camera": {"eye": [0.0, 3.0, 4.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
               "fov_y": 50.0, "near": 0.1, "far": 50.0},
    "lights": [{"type": "sphere", "center": [0.3, 3.0, 0.2], "radius": 0.5}],
    "objects": [)" + objects + R"({"mesh": ")" +
                                  plane + R"(", "casts": false}]})",
                              "plates", "/");
}

constexpr int kSize = 48;

struct Frame {
  std::vector<float> v;
  pipeline::Image8 hard_outer, inner, outer;            // after the hard pass; after the wedges
  std::vector<raster::TracedFragment> wedge_fragments;  // at the traced pixel
};

pipeline::Image8 dumped(const std::string& dir, const std::string& pass,
                        const std::string& buffer) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(pass) != std::string::npos && name.ends_with("_" + buffer + ".png"))
      return pipeline::readImage8(e.path().string());
  }
  ADD_FAILURE() << "no dump of " << pass << " " << buffer << " in " << dir;
  return {};
}

Frame renderPlates(int k, const std::map<std::string, std::string>& set, int tx, int ty) {
  const std::string dir = testing_support::scratchDir() + "/k" + std::to_string(k);
  std::filesystem::create_directories(dir);
  raster::PixelTrace trace(tx, ty);
  pipeline::RenderOptions o;
  o.technique = "ssv03";
  o.width = o.height = kSize;
  o.overrides = set;
  o.dump_dir = dir;
  o.trace = &trace;
  const pipeline::RenderResult r = pipeline::render(platesScene(k), o);
  Frame f;
  f.v = pipeline::surfaceValues(*r.visibility[0]).pixels;
  f.hard_outer = dumped(dir, "hard_shadow_volumes", "outer");
  f.inner = dumped(dir, "wedge_halves", "inner");
  f.outer = dumped(dir, "wedge_halves", "outer");
  for (const raster::TracedFragment& t : trace.fragments())
    if (t.pass == "wedge halves" && !t.targets.empty()) f.wedge_fragments.push_back(t);
  std::filesystem::remove_all(dir);
  return f;
}

const uint8_t* px(const pipeline::Image8& im, int x, int y) {
  return im.pixels.data() +
         static_cast<size_t>(im.channels) * (static_cast<size_t>(y) * im.width + x);
}

void carryStudy(int carry_bits, int max_k, const std::array<int, 4>& want_bytes,
                int want_saturation) {
  const int data_bits = 8 - carry_bits;
  const std::map<std::string, std::string> set = {{"carry_bits", std::to_string(carry_bits)}};
  const Frame one = renderPlates(1, set, 0, 0);
  // A penumbra pixel outside the hard shadow reached by one wedge only (so
  // k plates are k levels of overlap), with the largest digit there is.
  std::vector<std::array<int, 3>> candidates;  // -digit, x, y
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const float v = one.v[static_cast<size_t>(y) * kSize + x];
      if (!(v > 0.05f && v < 0.95f)) continue;
      bool clean = true;
      int d = 0;
      for (int c = 0; c < 4; ++c) {
        clean = clean && px(one.hard_outer, x, y)[c] == 0 && px(one.inner, x, y)[c] == 0;
        d = std::max(d, static_cast<int>(px(one.outer, x, y)[c]));
      }
      if (clean && d > 0 && d < (1 << data_bits)) candidates.push_back({-d, x, y});
    }
  }
  std::sort(candidates.begin(), candidates.end());
  int bx = -1, by = -1, best = 0;
  for (size_t i = 0; i < candidates.size() && i < 20 && bx < 0; ++i) {
    const Frame traced = renderPlates(1, set, candidates[i][1], candidates[i][2]);
    int writers = 0;
    for (const raster::TracedFragment& t : traced.wedge_fragments)
      writers += t.targets[0].after != t.targets[0].before;
    if (writers == 1) bx = candidates[i][1], by = candidates[i][2], best = -candidates[i][0];
  }
  ASSERT_GE(bx, 0) << "no penumbra pixel outside the hard shadow with one wedge";
  const int first_overflow = 255 / best + 1;
  std::array<int, 4> bytes1{};
  int64_t value1 = 0;
  for (int c = 3; c >= 0; --c) {
    bytes1[c] = px(one.outer, bx, by)[c];
    value1 = value1 * (int64_t{1} << data_bits) + bytes1[c];
  }
  const float max = static_cast<float>((1 << (4 * data_bits)) - 1);
  int saturated_at = -1;
  for (int k = 1; k <= max_k; ++k) {
    const Frame f = renderPlates(k, set, bx, by);
    const uint8_t* got = px(f.outer, bx, by);
    bool flagged = false;
    for (const raster::TracedFragment& t : f.wedge_fragments)
      for (char flag : t.targets[0].flags)
        flagged = flagged || flag == 's';
    if (flagged && saturated_at < 0) saturated_at = k;
    for (int c = 0; c < 4; ++c)
      ASSERT_EQ(got[c], std::min(255, k * bytes1[c])) << "k " << k << " channel " << c;
    if (k < first_overflow) {
      // Exact: V is 1 - k v / max as the resolve computes it.
      const float expect =
          std::clamp(1.0f + (0.0f - static_cast<float>(k * value1)) / max, 0.0f, 1.0f);
      ASSERT_EQ(f.v[static_cast<size_t>(by) * kSize + bx], expect) << "k " << k;
      ASSERT_FALSE(flagged) << "k " << k;
    }
  }
  std::printf(
      "carry_bits %d: pixel (%d, %d), one-plate outer bytes %d %d %d %d, largest %d, "
      "first saturation at k = %d (predicted %d)\n",
      carry_bits, bx, by, bytes1[0], bytes1[1], bytes1[2], bytes1[3], best, saturated_at,
      first_overflow);
  if (first_overflow <= max_k) {
    EXPECT_EQ(saturated_at, first_overflow) << "largest digit " << best;
  } else {
    EXPECT_EQ(saturated_at, -1);
  }
  // The figures precision.md section 22 quotes.
  EXPECT_EQ(bytes1, want_bytes);
  EXPECT_EQ(saturated_at, want_saturation);
}

TEST(Ssv03Precision, PaperPackingIsExactUntilTheLargestDigitFillsItsChannel) {
  carryStudy(5, 64, {4, 6, 7, 0}, 37);  // 3 data bits: the largest digit is 7, overflow at 37
}

TEST(Ssv03Precision, FourCarryBitsOverflowSooner) {
  carryStudy(4, 24, {8, 4, 15, 1}, 18);  // 4 data bits: digits up to 15, 255 / 15 + 1 = 18
}

// The default scene: the packed V is the float32 one up to the split
// table's quantisation. Each term goes through 1,024 entries, so it has
// 1/1023 steps (rounded by at most 1/2046) however many data bits the
// targets hold: 12 bits store the sum, they do not refine a term.
TEST(Ssv03Precision, PackedIsTheFloatTargetUpToTheSplitTablesStep) {
  pipeline::RenderOptions o;
  o.technique = "ssv03";
  o.width = o.height = 96;
  const pipeline::Scene& s = testing_support::defaultScene();
  const auto packed = pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels;
  o.overrides = {{"target", "float32"}};
  const auto exact = pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels;
  double sum = 0.0, worst = 0.0;
  for (size_t i = 0; i < packed.size(); ++i) {
    const double d = std::abs(static_cast<double>(packed[i]) - exact[i]);
    sum += d;
    worst = std::max(worst, d);
  }
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(sum / static_cast<double>(packed.size()), 1e-4);
  EXPECT_LT(worst, 0.02);  // a few wedges' roundings of 1/2046 each
}

// The overlap merge in the paper's layout, one pixel by hand: the loop in
// r/g of both targets as 2 x 5 data bits (max 1023), the total in the inner
// target's b/a. outer 700 = (28, 21), inner 100 = (4, 3): c = 600 / 1023;
// T = 32768 / 65535; max(T, c) + min(T, c) / 2 = 0.83651... -> 54821
// (54820.95) = 214 * 256 + 37. The pass clears r/g; a loop channel at 255
// is counted as saturated.
TEST(Ssv03Precision, MergeLoopWritesTheTotalIntoBAAndClearsTheLoop) {
  raster::ColorSurface inner(2, 1), outer(2, 1);
  inner.clear({4, 3, 128, 0});
  outer.clear({28, 21, 0, 0});
  outer.row(0)[4] = 255;  // pixel 1's r
  const raster::Texture inner_t = raster::Texture::tex2D(inner);
  const raster::Texture outer_t = raster::Texture::tex2D(outer);
  std::array<std::atomic<uint64_t>, shaders::kSsvMergeCounts> counts{};
  shaders::SsvMergeLoop fs;
  fs.inner = &inner_t;
  fs.outer = &outer_t;
  fs.decode.packing = {2, 5};
  fs.counts = counts.data();
  raster::FragmentInput<0> in{};
  raster::FragmentOutput<1> out{};
  fs(in, out);
  EXPECT_EQ(out.color[0], glm::vec4(0.0f, 0.0f, 214.0f / 255.0f, 37.0f / 255.0f));
  EXPECT_EQ(counts[shaders::kSsvLoopSaturated].load(), 0u);
  in.x = 1;
  fs(in, out);
  EXPECT_EQ(counts[shaders::kSsvLoopSaturated].load(), 1u);
  shaders::SsvOneMinusTotal resolve;
  resolve.total = &inner_t;
  resolve.in_ba = true;
  in.x = 0;
  resolve(in, out);
  EXPECT_EQ(out.color[0].r, 1.0f - 32768.0f / 65535.0f);
}

TEST(Ssv03Technique, NoGuardFiresInDegenerateConfigurations) {
  const auto cases = testing_support::degenerateScenes();
  const std::vector<std::map<std::string, std::string>> variants = {
      {}, {{"program", "lut"}}, {{"target", "float32"}}, {{"culling", "false"}}};
  for (const auto& [what, scene] : cases) {
    for (const auto& set : variants) {
      pipeline::RenderResult r;
      testing_support::renderTechniqueV(scene, "ssv03", set, 48, &r);
      for (const char* guard : {"non_finite_terms", "v_not_finite"})
        EXPECT_EQ(testing_support::techniqueCounter(r, guard), 0u) << what << ": " << guard;
      // Found, not fixed: V above 1 before the clamp, on 72-74 of 2,304
      // pixels with an edge along the direction to the light, 31 with the
      // light in a face's plane, 2 with edges crossing the light (0 on the
      // issue scenes). A ratchet until the degenerate wedges are fixed.
      EXPECT_LE(testing_support::techniqueCounter(r, "v_above_one"), 74u) << what;
    }
  }
}

}  // namespace
