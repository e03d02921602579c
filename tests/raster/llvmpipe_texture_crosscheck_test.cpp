// Texture sampling and the float-to-UNORM8 write against llvmpipe: a 16 x 16
// texture of random texels (RGBA8 bytes, or RGBA16F half codes of every
// exponent, denormals included) sampled nearest and bilinear, clamp to edge,
// at 65,536 coordinates a pass, by a GLSL 1.20 program on llvmpipe (Mesa,
// OSMesa) and by raster::sample under each precision preset, the result
// written to RGBA32F on both sides and compared bit for bit. Two coordinate
// grids: steps of 1/4096 (whole 1/256 texel steps: the weights need no
// rounding, so only the decode and the filter's arithmetic can differ) and
// steps of 2^-20 (finer than any sub-texel grid: the weights' quantization
// shows too). Every coordinate is an integer times a power of two, computed
// exactly on both sides, so the samplers see the same s and t. Under the
// llvmpipe preset every value must match; the counts under the other
// presets are printed for the record.
//
// The write: floats around every UNORM8 rounding boundary (k + 1/2) / 255,
// their neighbours, random floats, and the edges (-0, negatives, 1, above 1,
// infinities, NaN) written without blending into an RGBA8 target; bytes
// compared. The values reach llvmpipe through an RGBA32F texture sampled at
// texel centres (nearest: the value as stored).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "raster/convert.hpp"
#include "raster/device.hpp"
#include "raster/precision_model.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/osmesa_peer.hpp"

namespace {

constexpr int kSize = 256;  // the target: 65,536 coordinates
constexpr int kTexels = 16;

// s, t from the pixel centre (x + 1/2, y + 1/2), as both sides compute them:
// coarse: s = (19 x - 300) / 4096, t = (17 y - 200) / 4096;
// fine:   s = (4099 x + 7 y - 50000) / 2^20, t = (4093 y + 11 x - 40000) / 2^20.
// Each product and sum is an exact integer (or half-integer) in float.
struct Grid {
  bool fine;
  void coordinates(float px, float py, float& s, float& t) const {
    if (!fine) {
      s = (px * 19.0f - 309.5f) * 0x1p-12f;
      t = (py * 17.0f - 208.5f) * 0x1p-12f;
    } else {
      s = (px * 4099.0f + py * 7.0f - 52053.0f) * 0x1p-20f;
      t = (py * 4093.0f + px * 11.0f - 42052.0f) * 0x1p-20f;
    }
  }
  std::string glsl() const {
    const std::string st =
        !fine ? "vec2((p.x * 19.0 - 309.5) * 0.000244140625, (p.y * 17.0 - 208.5) * "
                "0.000244140625)"
              : "vec2((p.x * 4099.0 + p.y * 7.0 - 52053.0) * 0.00000095367431640625, (p.y * "
                "4093.0 + p.x * 11.0 - 42052.0) * 0.00000095367431640625)";
    return "#version 120\nuniform sampler2D tex;\nvoid main() {\n  vec2 p = gl_FragCoord.xy;\n"
           "  gl_FragColor = texture2D(tex, " +
           st + ");\n}\n";
  }
};

struct SampleProgram {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* texture = nullptr;
  raster::SamplerState sampler;
  Grid grid;
  auto sampledTextures() const { return std::array{texture}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    float s, t;
    grid.coordinates(static_cast<float>(in.x) + 0.5f, static_cast<float>(in.y) + 0.5f, s, t);
    out.color[0] = raster::sample(*texture, sampler, *in.model, s, t);
  }
};

const std::vector<glm::vec4> kFullScreen = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                            {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
const std::vector<uint32_t> kSequence = {0, 1, 2, 3, 4, 5};

raster::PipelineState plainState() {
  raster::PipelineState s;
  s.depth_stencil.depth_test = false;
  s.depth_stencil.depth_write = false;
  return s;
}

// The texture's bytes: random RGBA8, or random half codes of every exponent
// but the infinity/NaN one, signs included.
std::vector<uint8_t> randomTexels(raster::ColorFormat format) {
  std::mt19937 rng(format == raster::ColorFormat::RGBA8_UNORM ? 81u : 161u);
  const size_t n = static_cast<size_t>(kTexels) * kTexels * 4;
  std::vector<uint8_t> bytes;
  if (format == raster::ColorFormat::RGBA8_UNORM) {
    for (size_t i = 0; i < n; ++i)
      bytes.push_back(static_cast<uint8_t>(rng() & 0xffu));
    return bytes;
  }
  for (size_t i = 0; i < n; ++i) {
    const uint32_t exponent = rng() % 31u, mantissa = rng() & 0x3ffu, sign = rng() & 1u;
    const auto h = static_cast<uint16_t>((sign << 15) | (exponent << 10) | mantissa);
    bytes.push_back(static_cast<uint8_t>(h & 0xffu));
    bytes.push_back(static_cast<uint8_t>(h >> 8));
  }
  return bytes;
}

struct Case {
  raster::ColorFormat format;
  raster::Filter filter;
  Grid grid;
  std::string name() const {
    return std::string(format == raster::ColorFormat::RGBA8_UNORM ? "RGBA8" : "RGBA16F") +
           (filter == raster::Filter::Nearest ? " nearest" : " bilinear") +
           (grid.fine ? ", 2^-20 grid" : ", 1/4096 grid");
  }
};

std::vector<float> llvmpipeSamples(const Case& c, const std::vector<uint8_t>& bytes) {
  peer::OsMesaPeer gl(kSize, kSize);
  gl.useFloatTarget();
  gl.useFragmentProgram(c.grid.glsl());
  const bool bilinear = c.filter == raster::Filter::Bilinear;
  if (c.format == raster::ColorFormat::RGBA8_UNORM) {
    gl.useTexture(kTexels, kTexels, std::span<const uint8_t>(bytes), bilinear);
  } else {
    std::vector<uint16_t> codes(bytes.size() / 2);
    std::memcpy(codes.data(), bytes.data(), bytes.size());
    gl.useTexture(kTexels, kTexels, std::span<const uint16_t>(codes), bilinear);
  }
  const uint8_t zero[4] = {0, 0, 0, 0};
  gl.clear(zero, 1.0f, 0);
  gl.draw(plainState(), kFullScreen, {}, kSequence);
  gl.finish();
  return gl.readColorFloat();
}

std::vector<float> rasterSamples(const Case& c, const std::vector<uint8_t>& bytes,
                                 const raster::PrecisionModel& model) {
  raster::ColorSurface texels(kTexels, kTexels, c.format);
  const size_t pitch = static_cast<size_t>(texels.pitch());
  for (int j = 0; j < kTexels; ++j)
    std::memcpy(texels.row(j), bytes.data() + j * pitch, pitch);
  const raster::Texture texture = raster::Texture::tex2D(texels);
  raster::ColorSurface target(kSize, kSize, raster::ColorFormat::RGBA32F);
  raster::Framebuffer fb;
  fb.color[0] = &target;
  raster::Device device({.threads = 2, .precision = model});
  const SampleProgram fs{&texture, raster::SamplerState{c.filter}, c.grid};
  device.draw(fb, plainState(), std::span<const glm::vec4>(kFullScreen),
              std::span<const uint32_t>(kSequence), shaders::ClipPositionVertex{}, fs);
  std::vector<float> out(static_cast<size_t>(kSize) * kSize * 4);
  std::memcpy(out.data(), target.bytes().data(), out.size() * sizeof(float));
  return out;
}

struct Difference {
  size_t count = 0;
  double largest = 0.0;
  std::string first;
};

Difference compare(const std::vector<float>& ours, const std::vector<float>& theirs) {
  Difference d;
  for (size_t i = 0; i < ours.size(); ++i) {
    if (std::bit_cast<uint32_t>(ours[i]) == std::bit_cast<uint32_t>(theirs[i])) continue;
    d.largest = std::max(d.largest, std::fabs(static_cast<double>(ours[i]) - theirs[i]));
    if (d.count++ < 4) {
      char line[160];
      std::snprintf(line, sizeof line, "  pixel %zu ch %zu: ours %.9g llvmpipe %.9g\n", i / 4,
                    i % 4, static_cast<double>(ours[i]), static_cast<double>(theirs[i]));
      d.first += line;
    }
  }
  return d;
}

TEST(TextureCrossCheck, SamplingEqualsLlvmpipeUnderItsPreset) {
  std::vector<Case> cases;
  for (const raster::ColorFormat f :
       {raster::ColorFormat::RGBA8_UNORM, raster::ColorFormat::RGBA16F})
    for (const raster::Filter filter : {raster::Filter::Nearest, raster::Filter::Bilinear})
      for (const bool fine : {false, true})
        cases.push_back({f, filter, Grid{fine}});
  for (const Case& c : cases) {
    const std::vector<uint8_t> bytes = randomTexels(c.format);
    const std::vector<float> theirs = llvmpipeSamples(c, bytes);
    for (const char* preset : {"reference", "d3d11", "llvmpipe"}) {
      const Difference d = compare(rasterSamples(c, bytes, *raster::presetModel(preset)), theirs);
      std::printf("%s under %s: %zu of %zu values differ, largest %.3g\n", c.name().c_str(), preset,
                  d.count, theirs.size(), d.largest);
      if (std::string(preset) == "llvmpipe") {
        EXPECT_EQ(d.count, 0u) << c.name() << ": " << d.count << " values differ\n" << d.first;
      }
    }
  }
}

// The values of the write check: every boundary (k + 1/2) / 255 rounded to
// float and its two neighbours each side, random floats in [0, 1], and the
// edges, cycled over the target's 262,144 channels.
std::vector<float> writeValues() {
  std::vector<float> v;
  for (int k = 0; k < 255; ++k) {
    float b = static_cast<float>((k + 0.5) / 255.0);
    v.push_back(b);
    float up = b, down = b;
    for (int i = 0; i < 2; ++i) {
      up = std::nextafter(up, 2.0f);
      down = std::nextafter(down, -1.0f);
      v.push_back(up);
      v.push_back(down);
    }
  }
  const float inf = std::numeric_limits<float>::infinity();
  for (const float e : {0.0f, -0.0f, -0.25f, 1.0f, 1.5f, 1e30f, inf, -inf,
                        std::numeric_limits<float>::quiet_NaN(), 0x1p-149f, 0.5f})
    v.push_back(e);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  while (v.size() < static_cast<size_t>(kSize) * kSize * 4)
    v.push_back(unit(rng));
  return v;
}

struct WriteProgram {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const std::vector<float>* values = nullptr;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const float* p = values->data() + 4 * (static_cast<size_t>(in.y) * kSize + in.x);
    out.color[0] = glm::vec4(p[0], p[1], p[2], p[3]);
  }
};

TEST(TextureCrossCheck, FloatToUnorm8WritesEqualLlvmpipeUnderItsPreset) {
  const std::vector<float> values = writeValues();
  peer::OsMesaPeer gl(kSize, kSize);
  gl.useFragmentProgram(
      "#version 120\nuniform sampler2D tex;\nvoid main() {\n"
      "  gl_FragColor = texture2D(tex, gl_FragCoord.xy * 0.00390625);\n}\n");
  gl.useTexture(kSize, kSize, std::span<const float>(values), false);
  const uint8_t zero[4] = {0, 0, 0, 0};
  gl.clear(zero, 1.0f, 0);
  gl.draw(plainState(), kFullScreen, {}, kSequence);
  gl.finish();
  const std::vector<uint8_t> theirs = gl.readColor();
  for (const char* preset : {"reference", "d3d11", "llvmpipe"}) {
    raster::ColorSurface target(kSize, kSize);
    raster::Framebuffer fb;
    fb.color[0] = &target;
    raster::Device device({.threads = 2, .precision = *raster::presetModel(preset)});
    device.draw(fb, plainState(), std::span<const glm::vec4>(kFullScreen),
                std::span<const uint32_t>(kSequence), shaders::ClipPositionVertex{},
                WriteProgram{&values});
    size_t differing = 0;
    std::string first;
    for (size_t i = 0; i < theirs.size(); ++i) {
      const uint8_t ours = target.bytes()[i];
      if (ours == theirs[i]) continue;
      if (differing++ < 4) {
        char line[160];
        std::snprintf(line, sizeof line, "  %.9g (0x%08x): ours %d llvmpipe %d\n",
                      static_cast<double>(values[i]), std::bit_cast<uint32_t>(values[i]), ours,
                      theirs[i]);
        first += line;
      }
    }
    std::printf("float -> UNORM8 under %s: %zu of %zu channels differ\n", preset, differing,
                theirs.size());
    if (std::string(preset) == "llvmpipe") {
      EXPECT_EQ(differing, 0u) << first;
    }
  }
}

}  // namespace
