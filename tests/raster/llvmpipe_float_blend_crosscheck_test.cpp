// Blending into RGBA16F and RGBA32F against Mesa's llvmpipe, mode by mode:
// every factor pair with ADD (144) and SUBTRACT, REVERSE_SUBTRACT, MIN and
// MAX over 12 pairs each (192 modes). Each pixel of the target holds its own
// destination and receives its own source, both drawn by both renderers as
// one-pixel quads of flat colour (a first draw without blending writes the
// destination, so its conversion into the format is checked too), from a
// list of adversarial values: signed zeros, both widths' denormals, the half
// overflow edges (65504, 65519, 65520), values between half codes, 2^24 and
// its neighbours, large and small randoms. Under the llvmpipe preset every
// stored bit must equal llvmpipe's. The suite runs a 64 x 64 target;
// PENUMBRA_FULL_CROSSCHECK=1 runs 256 x 256 (every pair of listed values
// and more randoms).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/osmesa_peer.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::BlendFactor;
using raster::BlendOp;

std::vector<float> adversarialValues() {
  std::vector<float> v = {0.0f,        -0.0f,       1.0f,       -1.0f,    0.5f,         0.33333334f,
                          65504.0f,    65519.0f,    65520.0f,   65536.0f, -65504.0f,    -65520.0f,
                          0x1p-24f,    0x1p-25f,    0x1.8p-24f, 0x1p-14f, 0x1.ffcp-15f, 16777216.0f,
                          16777218.0f, 16777214.0f, 1e-40f,     -1e-40f,  1.5e-39f,     1e30f,
                          2050.0f,     32760.0f,    32764.0f,   0.1f,     3.0f,         1000.5f,
                          2.0f,        0.25f,       0.75f,      4096.0f,  -0.33333334f};
  return v;
}

struct Layout {
  int size = 64;
  std::vector<glm::vec4> dst, src;  // per pixel
};

// Pixel i's destination and source channels from the list (every pair of
// values for channel 0, shifted per channel), then random values.
Layout makeLayout(int size) {
  const std::vector<float> vals = adversarialValues();
  const size_t n = vals.size();
  testing_support::Pcg32 rng(7);
  auto random = [&] {
    const float u = static_cast<float>(rng.next() >> 8) / 16777216.0f;
    const uint32_t kind = rng.next() % 3;
    return kind == 0 ? u : kind == 1 ? (u - 0.5f) * 140000.0f : (u - 0.5f) * 4.0f;
  };
  Layout l;
  l.size = size;
  const size_t pixels = static_cast<size_t>(size) * size;
  for (size_t i = 0; i < pixels; ++i) {
    glm::vec4 d, s;
    for (int c = 0; c < 4; ++c) {
      if (i < n * n) {
        d[c] = vals[(i % n + 7 * c) % n];
        s[c] = vals[(i / n + 3 * c) % n];
      } else {
        d[c] = random();
        s[c] = random();
      }
    }
    // llvmpipe interpolates a flat colour as a0 + dadx x + dady y under
    // DAZ/FTZ, which turns -0 and denormals into +0: such values reach a
    // target through blending here, not through vertex colours.
    for (int c = 0; c < 4; ++c) {
      if (d[c] == 0.0f || std::fabs(d[c]) < 0x1p-126f) d[c] = 0.0f;
      if (s[c] == 0.0f || std::fabs(s[c]) < 0x1p-126f) s[c] = 0.0f;
    }
    l.dst.push_back(d);
    l.src.push_back(s);
  }
  return l;
}

testing_support::ColoredQuads pixelQuads(const Layout& l, const std::vector<glm::vec4>& colors) {
  testing_support::ColoredQuads q;
  for (int y = 0; y < l.size; ++y) {
    for (int x = 0; x < l.size; ++x) {
      const uint32_t b = static_cast<uint32_t>(q.clip.size());
      for (glm::vec2 p :
           {glm::vec2(x, y), glm::vec2(x + 1, y), glm::vec2(x + 1, y + 1), glm::vec2(x, y + 1)}) {
        q.clip.push_back(testing_support::windowToClip(p, 0.0f, 1.0f, l.size, l.size));
        q.color.push_back(colors[static_cast<size_t>(y) * l.size + x]);
      }
      q.indices.insert(q.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
  }
  return q;
}

struct Mode {
  BlendOp op;
  BlendFactor src, dst;
};

std::vector<Mode> everyMode() {
  std::vector<Mode> modes;
  for (int s = 0; s < 12; ++s)
    for (int d = 0; d < 12; ++d)
      modes.push_back({BlendOp::Add, static_cast<BlendFactor>(s), static_cast<BlendFactor>(d)});
  for (const BlendOp op :
       {BlendOp::Subtract, BlendOp::ReverseSubtract, BlendOp::Min, BlendOp::Max}) {
    for (int k = 0; k < 12; ++k)
      modes.push_back(
          {op, static_cast<BlendFactor>(k), static_cast<BlendFactor>((k * 5 + 3) % 12)});
  }
  return modes;
}

// The stored bits of every channel, ours and llvmpipe's, for one mode.
struct Bits {
  std::vector<uint32_t> ours, theirs;
};

// The stored bits of every channel of a surface (32-bit floats, half codes,
// 16-bit UNORM values), as OsMesaPeer::readChannels returns llvmpipe's.
std::vector<uint32_t> storedChannels(const raster::ColorSurface& s) {
  const raster::FormatInfo fi = raster::formatInfo(s.format());
  const int bytes = fi.bytes_per_pixel / fi.channels;
  std::vector<uint32_t> bits;
  for (size_t i = 0; i < s.bytes().size(); i += bytes) {
    uint32_t v = 0;
    std::memcpy(&v, s.bytes().data() + i, bytes);
    bits.push_back(v);
  }
  return bits;
}

// gl: one peer per format for all modes (a context per mode cost most of the
// suite's time), its target `format` already attached.
Bits blendBoth(peer::OsMesaPeer& gl, const Layout& l, raster::ColorFormat format, const Mode& m,
               const raster::PrecisionModel& model) {
  raster::PipelineState write, blend;
  blend.blend[0] = {true, m.op, m.op, m.src, m.dst, m.src, m.dst};
  blend.blend_constant = {0.3f, 0.7f, 2.0f, 0.5f};
  const testing_support::ColoredQuads dq = pixelQuads(l, l.dst), sq = pixelQuads(l, l.src);
  raster::ColorSurface ours(l.size, l.size, format);
  ours.clearColor(glm::vec4(0.0f));
  raster::Device d({.threads = 2, .precision = model});
  testing_support::drawColoredQuads(d, ours, write, dq);
  testing_support::drawColoredQuads(d, ours, blend, sq);
  const uint8_t zero[4] = {0, 0, 0, 0};
  gl.clear(zero, 1.0f, 0);
  gl.draw(write, dq.clip, dq.color, dq.indices);
  gl.draw(blend, sq.clip, sq.color, sq.indices);
  gl.finish();
  return {storedChannels(ours), gl.readChannels(format)};
}

int crosscheckSize() {
  const char* full = std::getenv("PENUMBRA_FULL_CROSSCHECK");
  return full != nullptr && std::string(full) == "1" ? 256 : 64;
}

class FloatBlend : public ::testing::TestWithParam<raster::ColorFormat> {};

// Every target format GL renders that raster blends in float or UNORM.
const auto kTargets = ::testing::Values(
    raster::ColorFormat::RGBA16F, raster::ColorFormat::RGBA32F, raster::ColorFormat::R32F,
    raster::ColorFormat::RG16F, raster::ColorFormat::R16_UNORM, raster::ColorFormat::R8_UNORM,
    raster::ColorFormat::RGBA8_UNORM);

std::string formatName(raster::ColorFormat f) {
  switch (f) {
    case raster::ColorFormat::RGBA16F:
      return "Rgba16f";
    case raster::ColorFormat::RGBA32F:
      return "Rgba32f";
    case raster::ColorFormat::R32F:
      return "R32f";
    case raster::ColorFormat::RG16F:
      return "Rg16f";
    case raster::ColorFormat::R8_UNORM:
      return "R8Unorm";
    case raster::ColorFormat::RGBA8_UNORM:
      return "Rgba8Unorm";
    default:
      return "R16Unorm";
  }
}

// PENUMBRA_CROSSCHECK_PRESETS=1 also counts the values that differ under the
// reference and d3d11 presets (printed, not asserted).
bool everyPreset() {
  const char* v = std::getenv("PENUMBRA_CROSSCHECK_PRESETS");
  return v != nullptr && std::string(v) == "1";
}

TEST_P(FloatBlend, EveryModeEqualsLlvmpipeUnderItsModel) {
  const Layout l = makeLayout(crosscheckSize());
  const int channels = raster::formatInfo(GetParam()).channels;
  std::vector<const char*> presets = {"llvmpipe"};
  if (everyPreset()) presets.insert(presets.end(), {"reference", "d3d11"});
  peer::OsMesaPeer gl(l.size, l.size);
  gl.useTarget(GetParam());
  for (const char* preset : presets) {
    size_t differing = 0, modes_differing = 0, values = 0;
    std::string first;
    for (const Mode& m : everyMode()) {
      const Bits b = blendBoth(gl, l, GetParam(), m, *raster::presetModel(preset));
      size_t here = 0;
      for (size_t i = 0; i < b.ours.size(); ++i) {
        if (b.ours[i] == b.theirs[i]) continue;
        if (here++ == 0 && first.size() < 2000) {
          const size_t px = i / channels, ch = i % channels;
          char line[256];
          std::snprintf(line, sizeof line,
                        "op %d src %d dst %d pixel %zu ch %zu: dst %.9g src %.9g -> ours 0x%x "
                        "llvmpipe 0x%x\n",
                        static_cast<int>(m.op), static_cast<int>(m.src), static_cast<int>(m.dst),
                        px, ch, static_cast<double>(l.dst[px][ch]),
                        static_cast<double>(l.src[px][ch]), b.ours[i], b.theirs[i]);
          first += line;
        }
      }
      differing += here;
      modes_differing += here != 0;
      values += b.ours.size();
    }
    std::printf("%s under %s: %zu of %zu values differ in %zu modes\n",
                formatName(GetParam()).c_str(), preset, differing, values, modes_differing);
    if (std::string(preset) == "llvmpipe") {
      EXPECT_EQ(differing, 0u) << differing << " of " << values << " values differ in "
                               << modes_differing << " modes; first of each:\n"
                               << first;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, FloatBlend, kTargets,
                         [](const auto& info) { return formatName(info.param); });

}  // namespace

namespace {

// Values the vertex colours cannot carry (llvmpipe's interpolation turns -0
// and denormals into +0): each pixel's destination and source reach both
// renderers exactly, through a program. On llvmpipe the program samples an
// RGBA32F texture at texel centres (nearest: the stored value, loaded); on
// raster it outputs the value. A first draw without blending writes the
// destination (the plain write's own rule), the second blends the source.
// NaN results compare as NaN, whatever their payloads.
std::vector<float> specialValues() {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> v = {
      0.0f,       -0.0f,    1e-40f, -1e-40f,  0x1p-149f,
      -0x1p-149f, 0x1p-24f, inf,    -inf,     std::numeric_limits<float>::quiet_NaN(),
      1.0f,       -1.0f,    0.5f,   65504.0f, 65520.0f,
      -65520.0f,  1e30f,    -1e30f, 2.0f,     0.33333334f};
  return v;
}

constexpr const char* kTexelProgram =
    "#version 120\nuniform sampler2D tex;\nuniform float inv_size;\nvoid main() {\n"
    "  gl_FragColor = texture2D(tex, gl_FragCoord.xy * inv_size);\n}\n";

struct ValueProgram {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const std::vector<glm::vec4>* values = nullptr;
  int size = 0;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = (*values)[static_cast<size_t>(in.y) * size + in.x];
  }
};

struct SpecialLayout {
  int size = 32;
  std::vector<glm::vec4> dst, src;
};

SpecialLayout specialLayout() {
  const std::vector<float> vals = specialValues();
  const size_t n = vals.size();
  SpecialLayout l;
  for (size_t i = 0; i < static_cast<size_t>(l.size) * l.size; ++i) {
    glm::vec4 d, s;
    for (int c = 0; c < 4; ++c) {
      d[c] = vals[(i % n + 7 * c) % n];
      s[c] = vals[(i / n + 3 * c) % n];
    }
    l.dst.push_back(d);
    l.src.push_back(s);
  }
  return l;
}

std::vector<float> flat(const std::vector<glm::vec4>& v) {
  std::vector<float> f;
  for (const glm::vec4& x : v)
    f.insert(f.end(), {x.r, x.g, x.b, x.a});
  return f;
}

// gl: one peer per format for all modes, its target `format` attached and
// kTexelProgram in use.
Bits blendSpecial(peer::OsMesaPeer& gl, const SpecialLayout& l, raster::ColorFormat format,
                  const Mode* m, const raster::PrecisionModel& model) {
  raster::PipelineState write, blend;
  if (m != nullptr) blend.blend[0] = {true, m->op, m->op, m->src, m->dst, m->src, m->dst};
  blend.blend_constant = {0.3f, 0.7f, 2.0f, 0.5f};
  const std::vector<glm::vec4> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                       {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
  const std::vector<uint32_t> idx = {0, 1, 2, 3, 4, 5};
  raster::ColorSurface ours(l.size, l.size, format);
  ours.clearColor(glm::vec4(0.0f));
  raster::Framebuffer fb;
  fb.color[0] = &ours;
  raster::Device d({.threads = 2, .precision = model});
  d.draw(fb, write, std::span<const glm::vec4>(quad), std::span<const uint32_t>(idx),
         shaders::ClipPositionVertex{}, ValueProgram{&l.dst, l.size});
  if (m != nullptr) {
    d.draw(fb, blend, std::span<const glm::vec4>(quad), std::span<const uint32_t>(idx),
           shaders::ClipPositionVertex{}, ValueProgram{&l.src, l.size});
  }
  const uint8_t zero[4] = {0, 0, 0, 0};
  gl.clear(zero, 1.0f, 0);
  const std::vector<float> dst = flat(l.dst), src = flat(l.src);
  gl.useTexture(l.size, l.size, std::span<const float>(dst), false);
  gl.draw(write, quad, {}, idx);
  if (m != nullptr) {
    gl.finish();
    gl.useTexture(l.size, l.size, std::span<const float>(src), false);
    gl.draw(blend, quad, {}, idx);
  }
  gl.finish();
  const raster::FormatInfo fi = raster::formatInfo(format);
  const bool half = fi.kind == raster::ChannelKind::Half;
  const bool unorm = fi.kind == raster::ChannelKind::Unorm;
  auto nan_as_one = [&](uint32_t bits) {
    if (unorm) return bits;
    const bool nan = half ? (bits & 0x7c00u) == 0x7c00u && (bits & 0x3ffu) != 0
                          : std::isnan(std::bit_cast<float>(bits));
    return nan ? 0xffffffffu : bits;
  };
  Bits b{storedChannels(ours), gl.readChannels(format)};
  for (uint32_t& v : b.ours)
    v = nan_as_one(v);
  for (uint32_t& v : b.theirs)
    v = nan_as_one(v);
  return b;
}

class SpecialInputs : public ::testing::TestWithParam<raster::ColorFormat> {};

// The plain write first (no mode), then every mode.
TEST_P(SpecialInputs, SignedZerosDenormalsInfinitiesAndNanEqualLlvmpipe) {
  const SpecialLayout l = specialLayout();
  const int channels = raster::formatInfo(GetParam()).channels;
  std::vector<Mode> modes = everyMode();
  size_t differing = 0, modes_differing = 0, values = 0;
  std::string first;
  peer::OsMesaPeer gl(l.size, l.size);
  gl.useTarget(GetParam());
  gl.useFragmentProgram(kTexelProgram);
  gl.setUniform("inv_size", 1.0f / static_cast<float>(l.size));
  for (size_t k = 0; k <= modes.size(); ++k) {
    const Mode* m = k == 0 ? nullptr : &modes[k - 1];
    const Bits b = blendSpecial(gl, l, GetParam(), m, raster::llvmpipeModel());
    size_t here = 0;
    for (size_t i = 0; i < b.ours.size(); ++i) {
      if (b.ours[i] == b.theirs[i]) continue;
      if (here++ == 0 && first.size() < 3000) {
        const size_t px = i / channels, ch = i % channels;
        char line[256];
        std::snprintf(line, sizeof line,
                      "%s op %d src %d dst %d pixel %zu ch %zu: dst %.9g src %.9g -> ours 0x%x "
                      "llvmpipe 0x%x\n",
                      m == nullptr ? "write" : "blend", m ? static_cast<int>(m->op) : -1,
                      m ? static_cast<int>(m->src) : -1, m ? static_cast<int>(m->dst) : -1, px, ch,
                      static_cast<double>(l.dst[px][ch]), static_cast<double>(l.src[px][ch]),
                      b.ours[i], b.theirs[i]);
        first += line;
      }
    }
    differing += here;
    modes_differing += here != 0;
    values += b.ours.size();
  }
  EXPECT_EQ(differing, 0u) << differing << " of " << values << " values differ in "
                           << modes_differing << " of " << modes.size() + 1
                           << " modes (the plain write first); first of each:\n"
                           << first;
}

INSTANTIATE_TEST_SUITE_P(Formats, SpecialInputs, kTargets,
                         [](const auto& info) { return formatName(info.param); });

}  // namespace
