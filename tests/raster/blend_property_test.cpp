// Property tests (rapidcheck) of blending against integer models.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::BlendFactor;
using raster::BlendOp;

struct Value {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  glm::vec4 v;
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.color[0] = v;
  }
};

const std::vector<glm::vec4> kQuad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                      {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};

void blendValue(raster::Device& d, raster::ColorSurface& t, BlendOp op, glm::vec4 v) {
  raster::Framebuffer fb;
  fb.color[0] = &t;
  raster::PipelineState s;
  s.blend[0] = {
      true, op, op, BlendFactor::One, BlendFactor::One, BlendFactor::One, BlendFactor::One};
  d.draw(fb, s, std::span<const glm::vec4>(kQuad), shaders::ClipPositionVertex{}, Value{v});
}

// A float32 channel counts exactly while the running total stays below 2^24.
RC_GTEST_PROP(BlendProperty, AdditiveR32fEqualsIntegerModelBelow2To24, ()) {
  const auto steps = *rc::gen::container<std::vector<int>>(rc::gen::inRange(0, 1 << 20));
  raster::ColorSurface t(8, 8, raster::ColorFormat::R32F);
  t.clearColor(glm::vec4(0.0f));
  raster::Device d({.threads = 1});
  int64_t total = 0;
  for (int s : steps) {
    if (total + s >= (int64_t{1} << 24)) break;
    total += s;
    blendValue(d, t, BlendOp::Add, glm::vec4(static_cast<float>(s)));
    RC_ASSERT(t.texel(3, 3).r == static_cast<float>(total));
  }
}

// SUBTRACT then ADD of the same value restores an RGBA8 texel unless the
// subtraction saturated at 0, under every model.
RC_GTEST_PROP(BlendProperty, SubtractThenAddRestoresRgba8UnlessSaturated, ()) {
  const int model_index = *rc::gen::inRange(0, 3);
  const raster::PrecisionModel models[] = {raster::referenceModel(), raster::d3d11Model(),
                                           raster::llvmpipeModel()};
  const int d0 = *rc::gen::inRange(0, 256), v = *rc::gen::inRange(0, 256);
  raster::ColorSurface t(8, 8);
  t.clear({static_cast<uint8_t>(d0), static_cast<uint8_t>(d0), static_cast<uint8_t>(d0),
           static_cast<uint8_t>(d0)});
  raster::Device d({.threads = 1, .precision = models[model_index]});
  const glm::vec4 value(raster::floatFromUnorm(static_cast<uint32_t>(v), 8));
  blendValue(d, t, BlendOp::ReverseSubtract, value);  // dst - src
  blendValue(d, t, BlendOp::Add, value);
  if (d0 >= v) {
    RC_ASSERT(static_cast<int>(t.row(2)[8]) == d0);
  } else {
    RC_ASSERT(static_cast<int>(t.row(2)[8]) == v);  // saturated at 0, then + v
  }
}

}  // namespace
