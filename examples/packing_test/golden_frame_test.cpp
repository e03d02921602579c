// Golden-image CI from a consumer's side: overlapping additive quads counted
// in an RGBA8 target (the kind of pass whose saturation a shader programmer
// wants pinned) and a whole penumbra frame of the shipped default scene,
// each compared to the bit with an approved golden in golden/ through the
// installed package's EXPECT_MATCHES_GOLDEN. To approve a change:
// PENUMBRA_UPDATE_GOLDENS=1 ctest, then review the diff of golden/.
#include <gtest/gtest.h>

#include <span>
#include <vector>

#include "pipeline/frame/render.hpp"
#include "pipeline/golden/golden_gtest.hpp"
#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/device.hpp"

namespace {

struct Constant {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  glm::vec4 value{0.0f};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.color[0] = value;
  }
};

struct ClipVertex {
  raster::VertexOutput<0> operator()(const glm::vec4& p) const { return {p, {}}; }
};

class GoldenFrame : public ::testing::Test {
 protected:
  void SetUp() override { pipeline::golden_testing::goldenDirectory() = PACKING_TEST_GOLDEN_DIR; }
};

TEST_F(GoldenFrame, OverlappingAdditiveQuadsSaturateAsApproved) {
  raster::ColorSurface target(32, 32);
  target.clear({0, 0, 0, 0});
  raster::Framebuffer fb;
  fb.color[0] = &target;
  raster::PipelineState add;
  add.blend[0] = raster::BlendState::additive();
  raster::Device device({.threads = 2});
  for (int i = 0; i < 6; ++i) {
    const float x0 = -1.0f + 0.25f * i, x1 = x0 + 1.0f;
    const std::vector<glm::vec4> quad = {{x0, -1, 0, 1}, {x1, -1, 0, 1}, {x1, 1, 0, 1},
                                         {x0, -1, 0, 1}, {x1, 1, 0, 1},  {x0, 1, 0, 1}};
    device.draw(fb, add, std::span<const glm::vec4>(quad), ClipVertex{},
                Constant{{0.3f, 0.1f, 0.05f, 0.25f}});
  }
  EXPECT_MATCHES_GOLDEN(target, "additive_quads");
}

TEST_F(GoldenFrame, DefaultSceneFrameIsApproved) {
  const pipeline::Scene scene = pipeline::loadScene(pipeline::sceneDirectory() + "/default.json");
  pipeline::RenderOptions options;
  options.technique = "hard-sv";
  options.width = options.height = 64;
  EXPECT_MATCHES_GOLDEN(pipeline::render(scene, options), "default_hard_sv_64");
}

}  // namespace
