// The late depth and stencil path against llvmpipe: a program that discards
// and writes its own depth, so the tests run after it, drawn through every
// depth compare function and every stencil op (as fail, depth-fail and pass
// ops), on llvmpipe (Mesa, OSMesa, a GLSL 1.20 program) and on raster/ under
// the llvmpipe preset. The program's depth and its discards depend on the
// pixel position only, in arithmetic both sides do exactly (a power-of-two
// scale, one addition, an integer modulo), so the comparisons decide alike:
// stencil and colour must match byte for byte, depth within one D24 step
// (the two float-to-D24 conversions may round apart). The discards and the
// late counters are held to counts made here from the same rule.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "raster/device.hpp"
#include "raster/precision_model.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/osmesa_peer.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

constexpr int kSize = 64;

// depth = offset + (x + 1/2) / 128; discarded where (x + y + 1) mod m is 0
// (m = 0: never); colour (offset, (x + 1/2) / 128, 0, 1).
struct LateProgram {
  static constexpr raster::FragmentTraits traits{
      .varyings = 0, .color_targets = 1, .writes_depth = true, .may_discard = true};
  float offset = 0.0f;
  float modulus = 0.0f;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const float fx = static_cast<float>(in.x) + 0.5f, fy = static_cast<float>(in.y) + 0.5f;
    if (modulus > 0.0f && std::fmod(fx + fy, modulus) < 1.0f) {
      out.discard = true;
      return;
    }
    out.depth = offset + fx * 0.0078125f;
    out.color[0] = glm::vec4(offset, fx * 0.0078125f, 0.0f, 1.0f);
  }
};

constexpr const char* kLateGlsl = R"(#version 120
uniform float offset;
uniform float modulus;
void main() {
  vec2 p = gl_FragCoord.xy;
  if (modulus > 0.0 && mod(p.x + p.y, modulus) < 1.0) discard;
  gl_FragDepth = offset + p.x * 0.0078125;
  gl_FragColor = vec4(offset, p.x * 0.0078125, 0.0, 1.0);
}
)";

bool discarded(int x, int y, float modulus) {
  return modulus > 0.0f && (x + y + 1) % static_cast<int>(modulus) == 0;
}

// 0, 1, ..., n - 1: the peer draws indexed triangle lists.
std::vector<uint32_t> sequence(size_t n) {
  std::vector<uint32_t> v(n);
  for (size_t i = 0; i < n; ++i)
    v[i] = static_cast<uint32_t>(i);
  return v;
}

struct Draw {
  std::vector<glm::vec4> clip;
  float offset, modulus;
};

// A full-screen pair, a triangle over part of the screen (partial blocks),
// a full-screen pair again: depths equal to, below and above the first's.
std::vector<Draw> draws() {
  const std::vector<glm::vec4> full = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                       {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
  const std::vector<glm::vec4> part = {
      {-0.9f, -0.7f, 0, 1}, {0.8f, -0.2f, 0, 1}, {-0.3f, 0.9f, 0, 1}};
  return {{full, 0.25f, 0.0f}, {full, 0.25f, 3.0f}, {part, 0.125f, 4.0f}, {full, 0.375f, 5.0f}};
}

using raster::StencilOp;
constexpr StencilOp kOps[8] = {StencilOp::Keep,     StencilOp::Zero,    StencilOp::Replace,
                               StencilOp::IncrSat,  StencilOp::DecrSat, StencilOp::Invert,
                               StencilOp::IncrWrap, StencilOp::DecrWrap};

raster::PipelineState stateFor(raster::CompareFunc depth_func, int k, bool first) {
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  s.depth_stencil.depth_func = first ? raster::CompareFunc::Always : depth_func;
  s.depth_stencil.stencil_test = true;
  for (raster::StencilFaceState* f : {&s.depth_stencil.front, &s.depth_stencil.back}) {
    f->func = first ? raster::CompareFunc::Always
                    : (k % 2 == 0 ? raster::CompareFunc::NotEqual : raster::CompareFunc::LessEqual);
    f->ref = static_cast<uint8_t>(first ? 3 : 0x81);
    f->read_mask = k % 3 == 0 ? 0xff : 0x8f;
    f->write_mask = k % 4 == 3 ? 0x0f : 0xff;
    f->fail = kOps[k % 8];
    f->depth_fail = kOps[(k + 3) % 8];
    f->pass = first ? StencilOp::Replace : kOps[(k + 5) % 8];
  }
  return s;
}

TEST(LateTestsCrossCheck, DiscardAndWrittenDepthMatchLlvmpipe) {
  peer::OsMesaPeer gl(kSize, kSize);
  gl.useFragmentProgram(kLateGlsl);
  raster::Device device({.threads = 2, .counters = true, .precision = raster::llvmpipeModel()});
  const uint8_t clear_rgba[4] = {0, 0, 0, 0};
  uint64_t late_depth = 0, late_stencil = 0;
  for (int func = 0; func < 8; ++func) {
    const auto depth_func = static_cast<raster::CompareFunc>(func);
    for (int k = 0; k < 8; ++k) {
      testing_support::Target t(kSize, kSize);
      t.ds.clear(0.5f, 0x80);
      gl.clear(clear_rgba, 0.5, 0x80);
      bool first = true;
      for (const Draw& d : draws()) {
        const raster::PipelineState s = stateFor(depth_func, k, first);
        LateProgram fs{d.offset, d.modulus};
        const raster::DrawCounters c = device.draw(t.fb, s, std::span<const glm::vec4>(d.clip),
                                                   shaders::ClipPositionVertex{}, fs);
        gl.setUniform("offset", d.offset);
        gl.setUniform("modulus", d.modulus);
        gl.draw(s, d.clip, {}, sequence(d.clip.size()));
        // The discards are the rule's; the partition holds with the late
        // tests doing the work.
        if (d.clip.size() == 6) {
          uint64_t expected = 0;
          for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x)
              expected += discarded(x, y, d.modulus);
          EXPECT_EQ(c.fragments_discarded, expected);
        }
        EXPECT_EQ(c.fragments_shaded, c.fragments_discarded + c.fragments_late_stencil +
                                          c.fragments_late_depth + c.fragments_written);
        EXPECT_EQ(c.fragments_early_depth + c.fragments_early_stencil, 0u);
        late_depth += c.fragments_late_depth;
        late_stencil += c.fragments_late_stencil;
        first = false;
      }
      gl.finish();
      const std::vector<uint8_t> stencil = gl.readStencil();
      const std::vector<uint32_t> depth = gl.readDepth24();
      const std::vector<uint8_t> color = gl.readColor();
      size_t stencil_diff = 0, color_diff = 0, depth_far = 0;
      for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
          const size_t i = static_cast<size_t>(y) * kSize + x;
          stencil_diff += t.ds.stencilAt(x, y) != stencil[i];
          const int64_t dd = static_cast<int64_t>(t.ds.depthKeyAt(x, y)) - depth[i];
          depth_far += dd > 1 || dd < -1;
          for (int ch = 0; ch < 4; ++ch)
            color_diff += t.color.row(y)[4 * x + ch] != color[4 * i + ch];
        }
      }
      EXPECT_EQ(stencil_diff, 0u) << "depth func " << func << " ops " << k;
      EXPECT_EQ(color_diff, 0u) << "depth func " << func << " ops " << k;
      EXPECT_EQ(depth_far, 0u) << "depth func " << func << " ops " << k;
    }
  }
  EXPECT_GT(late_depth, 10000u);  // the late tests rejected fragments, both kinds
  EXPECT_GT(late_stencil, 10000u);
}

// The early path: no program (raster's NullFragment and GL's fixed
// function, colour writes off), every (pass, depth-fail) pair of stencil ops
// under stencil func ALWAYS, where raster applies whole 8 x 8 blocks in the
// ops' affine encodings when both have one (Keep, Zero, Replace, Invert,
// IncrWrap, DecrWrap) and goes per fragment when not, and under NOTEQUAL
// with masks; every depth function; constant depths per draw (NDC 0, -0.5,
// 0.5: planes both sides interpolate exactly). Stencil byte for byte, depth
// within one D24 step.
TEST(EarlyTestsCrossCheck, EveryStencilOpOnTheBlockPathMatchesLlvmpipe) {
  constexpr int kEarly = 32;  // 16 blocks: every op on whole and partial blocks
  peer::OsMesaPeer gl(kEarly, kEarly);
  raster::Device device({.threads = 2, .counters = true, .precision = raster::llvmpipeModel()});
  const uint8_t clear_rgba[4] = {0, 0, 0, 0};
  const float z[4] = {0.0f, 0.0f, -0.5f, 0.5f};
  uint64_t early_depth = 0, checked = 0;
  for (int func = 0; func < 8; ++func) {
    for (int pass = 0; pass < 8; ++pass) {
      for (int zfail = 0; zfail < 8; ++zfail) {
        for (const bool always : {true, false}) {
          testing_support::Target t(kEarly, kEarly);
          t.ds.clear(0.5f, 0x80);
          gl.clear(clear_rgba, 0.5, 0x80);
          int n = 0;
          for (Draw d : draws()) {
            for (glm::vec4& v : d.clip)
              v.z = z[n];
            raster::PipelineState s;
            s.color_write_mask[0] = 0;
            s.depth_stencil.depth_test = true;
            s.depth_stencil.depth_write = true;
            s.depth_stencil.depth_func =
                n == 0 ? raster::CompareFunc::Always : static_cast<raster::CompareFunc>(func);
            s.depth_stencil.stencil_test = true;
            for (raster::StencilFaceState* f : {&s.depth_stencil.front, &s.depth_stencil.back}) {
              f->func =
                  always || n == 0 ? raster::CompareFunc::Always : raster::CompareFunc::NotEqual;
              f->ref = static_cast<uint8_t>(n == 0 ? 3 : 0x81);
              f->read_mask = always ? 0xff : 0x8f;
              f->write_mask = zfail % 2 == 0 ? 0xff : 0x3f;
              f->pass = n == 0 ? StencilOp::Replace : kOps[pass];
              f->depth_fail = kOps[zfail];
              f->fail = kOps[(pass + zfail + 1) % 8];
            }
            ++n;
            const raster::DrawCounters c =
                device.draw(t.fb, s, std::span<const glm::vec4>(d.clip),
                            shaders::ClipPositionVertex{}, raster::NullFragment{});
            gl.draw(s, d.clip, {}, sequence(d.clip.size()));
            EXPECT_EQ(c.fragments_shaded, c.fragments_written);  // nothing late
            early_depth += c.fragments_early_depth + c.fragments_hiz;
          }
          gl.finish();
          const std::vector<uint8_t> stencil = gl.readStencil();
          const std::vector<uint32_t> depth = gl.readDepth24();
          size_t stencil_diff = 0, depth_far = 0;
          for (int y = 0; y < kEarly; ++y) {
            for (int x = 0; x < kEarly; ++x) {
              const size_t i = static_cast<size_t>(y) * kEarly + x;
              stencil_diff += t.ds.stencilAt(x, y) != stencil[i];
              const int64_t dd = static_cast<int64_t>(t.ds.depthKeyAt(x, y)) - depth[i];
              depth_far += dd > 1 || dd < -1;
            }
          }
          ASSERT_EQ(stencil_diff, 0u) << "depth func " << func << " pass " << pass << " zfail "
                                      << zfail << (always ? " ALWAYS" : " NOTEQUAL");
          ASSERT_EQ(depth_far, 0u) << "depth func " << func << " pass " << pass;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 8u * 8u * 8u * 2u);
  EXPECT_GT(early_depth, 5000u);
}

}  // namespace
