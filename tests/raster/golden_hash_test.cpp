// One hash for every compiler, optimisation level and ISA: the test suite
// runs under GCC -O3 and Clang -O0 (scripts/test.sh), and both must produce
// these exact bytes for the bunny_plane passes. A change here is a change of
// a documented rule (docs/precision.md) and is reviewed as such.
#include <gtest/gtest.h>

#include <cstdio>

#include "pipeline/golden/fnv1a.hpp"
#include "pipeline/scene/bunny_plane.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using pipeline::fnv1a;

TEST(GoldenHash, BunnyPlanePassesAreTheSameBytesEverywhere) {
  const pipeline::BunnyPlaneScene scene = pipeline::makeBunnyPlane(256, 256);
  testing_support::Target t(256, 256);
  raster::Device d({.threads = 2});
  const raster::PipelineState a = pipeline::depthPrepassState(true);
  for (const pipeline::ClipMesh* m : {&scene.bunny, &scene.ground}) {
    std::vector<shaders::ColoredVertex> v;
    for (size_t i = 0; i < m->clip.size(); ++i)
      v.push_back({m->clip[i], m->color[i]});
    d.draw(t.fb, a, std::span<const shaders::ColoredVertex>(v),
           std::span<const uint32_t>(m->indices), shaders::ColoredVertexProgram{},
           shaders::InterpolatedColor{});
  }
  const raster::PipelineState b = pipeline::zpassShadowVolumeState(true);
  testing_support::drawClip(d, t, b, scene.shadow_quads.clip, scene.shadow_quads.indices);

  const uint64_t color = fnv1a(t.color.bytes().data(), t.color.bytes().size());
  const uint64_t depth = fnv1a(t.ds.depthKeys().data(), t.ds.depthKeys().size_bytes());
  const uint64_t stencil = fnv1a(t.ds.stencil().data(), t.ds.stencil().size());
  std::printf("color %016llx depth %016llx stencil %016llx\n", (unsigned long long)color,
              (unsigned long long)depth, (unsigned long long)stencil);
  EXPECT_EQ(color, 0x63c98e9ae89ee2efull);
  EXPECT_EQ(
      depth,
      0xd75b310d8f4c472eull);  // bunny normalised from the decimals in double (data/README.md)
  EXPECT_EQ(stencil, 0xf5cacc196612fdb4ull);
}

}  // namespace
