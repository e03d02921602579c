#include "bench/receiver_passes.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <span>
#include <vector>

#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/scene/bunny_plane.hpp"
#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/lighting.hpp"
#include "shaders_cpp/wedge02/penumbra_wedge.hpp"
#include "tests/support/osmesa_peer.hpp"

namespace bench {

namespace {

constexpr int kPassSize = 512;
constexpr float kFullLight = 255.0f;  // wedge02's default k

// The default scene's geometry as the frame builds it, and each receiver's
// corners as the arrays llvmpipe's draw takes.
struct PeerMesh {
  std::vector<glm::vec4> clip, world;
  std::vector<uint32_t> indices;
};
struct ReceiverScene {
  pipeline::SceneGeometry geometry;
  std::vector<size_t> receivers;  // objects that receive, in scene order
  std::vector<PeerMesh> peer;     // per receiver
};

const ReceiverScene& receiverScene() {
  static const ReceiverScene r = [] {
    ReceiverScene s;
    const pipeline::Scene scene = pipeline::loadScene(pipeline::sceneDirectory() + "/default.json");
    s.geometry = pipeline::buildSceneGeometry(scene, kPassSize, kPassSize);
    for (size_t o = 0; o < scene.objects.size(); ++o) {
      if (!scene.objects[o].receives) continue;
      s.receivers.push_back(o);
      PeerMesh& m = s.peer.emplace_back();
      for (const shaders::LitVertex& v : s.geometry.objects[o].corners) {
        m.clip.push_back(v.clip);
        m.world.emplace_back(v.world, 1.0f);
      }
      m.indices.resize(m.clip.size());
      std::iota(m.indices.begin(), m.indices.end(), 0u);
    }
    return s;
  }();
  return r;
}

raster::PipelineState receiverState() {  // pipeline::drawReceivers' state and batch
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Equal;
  return s;
}

// The light intensities: integers from -20 to 279, so both clamps fire.
int16_t lightIntensity(int x, int y) {
  return static_cast<int16_t>((7 * x + 13 * y) % 300 - 20);
}

// penumbra's device with the prepass drawn, and the pass's targets.
struct PenumbraReceivers {
  raster::Device device;
  raster::DepthStencilSurface ds{kPassSize, kPassSize, raster::DepthFormat::D24_UNORM_S8_UINT};
  raster::ColorSurface positions{kPassSize, kPassSize, raster::ColorFormat::RGBA32F};
  raster::ColorSurface li{kPassSize, kPassSize, raster::ColorFormat::R16_SINT};
  raster::ColorSurface v{kPassSize, kPassSize, raster::ColorFormat::R32F};

  explicit PenumbraReceivers(int threads, bool counters = false)
      : device({.threads = threads, .counters = counters}) {
    ds.clear(1.0f, 0);
    raster::Framebuffer prepass;
    prepass.depth_stencil = &ds;
    pipeline::drawDepthPrepass(device, prepass, receiverScene().geometry);
    for (int y = 0; y < kPassSize; ++y) {
      for (int x = 0; x < kPassSize; ++x) {
        const int16_t value = lightIntensity(x, y);
        std::memcpy(li.row(y) + 2 * x, &value, 2);
      }
    }
    v.clearColor(glm::vec4(0.0f));
  }

  template <class FS>
  raster::DrawCounters drawReceivers(raster::ColorSurface& target, const FS& fs) {
    raster::Framebuffer fb;
    fb.color[0] = &target;
    fb.depth_stencil = &ds;
    const raster::PipelineState s = receiverState();
    raster::BatchScope batch(device);  // as pipeline::drawReceivers batches them
    for (size_t o : receiverScene().receivers) {
      device.draw(fb, s,
                  std::span<const shaders::LitVertex>(receiverScene().geometry.objects[o].corners),
                  shaders::LitVertexProgram{}, fs);
    }
    return batch.submit();
  }

  raster::DrawCounters receiverPositions() {
    positions.clearColor(glm::vec4(0.0f));
    return drawReceivers(positions, shaders::WorldPosition{});
  }

  raster::DrawCounters resolve(std::atomic<uint64_t>* counts) {
    const raster::Texture source = raster::Texture::tex2D(li);
    shaders::LightIntensityResolve fs;
    fs.source = &source;
    fs.k = kFullLight;
    fs.counts = counts;
    return drawReceivers(v, fs);
  }

  raster::DrawCounters depthCopy() {
    const raster::Texture source = raster::Texture::depth2D(ds);
    shaders::CopyTexel copy;
    copy.source = &source;
    raster::Framebuffer fb;
    fb.color[0] = &v;
    return device.draw(fb, raster::PipelineState{},
                       std::span<const glm::vec4>(shaders::fullScreenQuad()),
                       shaders::ClipPositionVertex{}, copy);
  }
};

// The same for llvmpipe: its own target of `format` and the prepass drawn.
std::unique_ptr<peer::OsMesaPeer> llvmpipeReceivers(raster::ColorFormat format) {
  auto gl = std::make_unique<peer::OsMesaPeer>(kPassSize, kPassSize);
  gl->useTarget(format);
  const uint8_t black[4] = {0, 0, 0, 0};
  gl->clear(black, 1.0f, 0);
  const raster::PipelineState prepass = pipeline::depthPrepassState(false);
  for (const pipeline::ObjectGeometry& o : receiverScene().geometry.objects)
    gl->draw(prepass, o.clip, {}, o.indices);
  gl->finish();
  return gl;
}

void drawPeerReceivers(peer::OsMesaPeer& gl) {
  const raster::PipelineState s = receiverState();
  for (const PeerMesh& m : receiverScene().peer)
    gl.draw(s, m.clip, {}, m.indices, m.world);
}

std::vector<float> floatsOf(const std::vector<uint32_t>& bits) {
  std::vector<float> f;
  f.reserve(bits.size());
  for (uint32_t b : bits)
    f.push_back(std::bit_cast<float>(b));
  return f;
}

// Channel c of pixel (x, y) of a float surface of `channels` channels.
float channel(const raster::ColorSurface& s, int channels, int x, int y, int c) {
  float v = 0.0f;
  std::memcpy(&v, s.row(y) + 4 * (static_cast<size_t>(x) * channels + c), 4);
  return v;
}

// Pixels llvmpipe and penumbra disagree on, and pixels either wrote.
struct Agreement {
  int64_t written = 0, off = 0;
};
void report(benchmark::State& state, const Agreement& a) {
  state.counters["pixels_written"] = static_cast<double>(a.written);
  state.counters["pixels_off"] = static_cast<double>(a.off);
  if (a.written == 0 || a.off != 0)
    state.SkipWithError("llvmpipe's pass is not penumbra's (pixels_off)");
}

// R32F targets, bit for bit.
Agreement compareRed(const raster::ColorSurface& ours, const std::vector<float>& theirs) {
  Agreement a;
  for (int y = 0; y < kPassSize; ++y) {
    for (int x = 0; x < kPassSize; ++x) {
      const float o = channel(ours, 1, x, y, 0), t = theirs[static_cast<size_t>(y) * kPassSize + x];
      if (o != 0.0f || t != 0.0f) ++a.written;
      if (std::bit_cast<uint32_t>(o) != std::bit_cast<uint32_t>(t)) ++a.off;
    }
  }
  return a;
}

using Pass = raster::DrawCounters (*)(PenumbraReceivers&);

// The pass's counters, from a device that counts (the timed ones do not).
raster::DrawCounters countedPass(Pass pass) {
  PenumbraReceivers counted(1, true);
  return pass(counted);
}

void timePenumbra(benchmark::State& state, Pass pass) {
  PenumbraReceivers frame(static_cast<int>(state.range(0)));
  for (auto _ : state)
    pass(frame);
  const raster::DrawCounters c = countedPass(pass);
  state.counters["fragments_rasterized"] = static_cast<double>(c.fragments_rasterized);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c.fragments_shaded));
}

int64_t fragmentsShaded(Pass pass) {
  return static_cast<int64_t>(countedPass(pass).fragments_shaded);
}

raster::DrawCounters positionsPass(PenumbraReceivers& f) {
  return f.receiverPositions();
}
raster::DrawCounters resolvePass(PenumbraReceivers& f) {
  static std::array<std::atomic<uint64_t>, shaders::kResolveCounts> counts{};
  return f.resolve(counts.data());
}
raster::DrawCounters depthCopyPass(PenumbraReceivers& f) {
  return f.depthCopy();
}

constexpr const char* kWorldPositionGlsl = R"(#version 120
void main() { gl_FragColor = vec4(gl_TexCoord[0].xyz, 1.0); }
)";

constexpr const char* kLiResolveGlsl = R"(#version 120
uniform sampler2D li_tex;
uniform float inv_size;
uniform float k;
void main() {
  float li = texture2D(li_tex, gl_FragCoord.xy * inv_size).r;
  gl_FragColor = vec4(clamp(li, 0.0, k) / k);
}
)";

constexpr const char* kCopyGlsl = R"(#version 120
uniform sampler2D source;
uniform float inv_size;
void main() { gl_FragColor = vec4(texture2D(source, gl_FragCoord.xy * inv_size).r); }
)";

}  // namespace

void penumbraReceiverPositions(benchmark::State& state) {
  timePenumbra(state, positionsPass);
}

void llvmpipeReceiverPositions(benchmark::State& state) {
  const auto gl = llvmpipeReceivers(raster::ColorFormat::RGBA32F);
  gl->useFragmentProgram(kWorldPositionGlsl);
  for (auto _ : state) {
    gl->clearColor(glm::vec4(0.0f));
    drawPeerReceivers(*gl);
    gl->finish();
  }
  // The pixels written (w = 1) must be the same; llvmpipe interpolates in
  // its own way (measured: up to 8.5e-4 from penumbra's positions, which
  // reach 5 in size; largest_difference), so positions agree within 2e-3,
  // which a wrong varying or a missing perspective division exceeds.
  const std::vector<float> theirs = floatsOf(gl->readChannels(raster::ColorFormat::RGBA32F));
  PenumbraReceivers ours(1);
  ours.receiverPositions();
  Agreement a;
  float largest = 0.0f;
  for (int y = 0; y < kPassSize; ++y) {
    for (int x = 0; x < kPassSize; ++x) {
      const float* t = &theirs[(static_cast<size_t>(y) * kPassSize + x) * 4];
      if (channel(ours.positions, 4, x, y, 3) != t[3]) ++a.off;
      if (t[3] == 0.0f) continue;
      ++a.written;
      float d = 0.0f;
      for (int c = 0; c < 3; ++c)
        d = std::max(d, std::fabs(channel(ours.positions, 4, x, y, c) - t[c]));
      if (!(d <= 2e-3f)) ++a.off;
      largest = std::max(largest, d);
    }
  }
  state.counters["largest_difference"] = largest;
  report(state, a);
  state.SetItemsProcessed(state.iterations() * fragmentsShaded(positionsPass));
}

void penumbraLiResolve(benchmark::State& state) {
  timePenumbra(state, resolvePass);
}

void llvmpipeLiResolve(benchmark::State& state) {
  const auto gl = llvmpipeReceivers(raster::ColorFormat::R32F);
  std::vector<float> texels;
  for (int y = 0; y < kPassSize; ++y) {
    for (int x = 0; x < kPassSize; ++x)
      texels.insert(texels.end(), {static_cast<float>(lightIntensity(x, y)), 0.0f, 0.0f, 1.0f});
  }
  gl->useTexture(kPassSize, kPassSize, std::span<const float>(texels), false);
  gl->useFragmentProgram(kLiResolveGlsl);
  gl->setUniform("inv_size", 1.0f / kPassSize);
  gl->setUniform("k", kFullLight);
  gl->clearColor(glm::vec4(0.0f));
  for (auto _ : state) {
    drawPeerReceivers(*gl);
    gl->finish();
  }
  PenumbraReceivers ours(1);
  resolvePass(ours);
  report(state, compareRed(ours.v, floatsOf(gl->readChannels(raster::ColorFormat::R32F))));
  state.SetItemsProcessed(state.iterations() * fragmentsShaded(resolvePass));
}

void penumbraDepthCopy(benchmark::State& state) {
  timePenumbra(state, depthCopyPass);
}

void llvmpipeDepthCopy(benchmark::State& state) {
  const auto gl = llvmpipeReceivers(raster::ColorFormat::R32F);
  // penumbra's depths (llvmpipe's own differ in the last bits of some
  // pixels), so both copy the same values.
  PenumbraReceivers ours(1);
  std::vector<float> texels;
  for (int y = 0; y < kPassSize; ++y) {
    for (int x = 0; x < kPassSize; ++x)
      texels.insert(texels.end(), {ours.ds.depthAt(x, y), 0.0f, 0.0f, 1.0f});
  }
  gl->useTexture(kPassSize, kPassSize, std::span<const float>(texels), false);
  gl->useFragmentProgram(kCopyGlsl);
  gl->setUniform("inv_size", 1.0f / kPassSize);
  raster::PipelineState s;  // no depth test: every pixel
  for (auto _ : state) {
    gl->draw(s, shaders::fullScreenQuad(), {}, std::vector<uint32_t>{0, 1, 2, 3, 4, 5});
    gl->finish();
  }
  depthCopyPass(ours);
  report(state, compareRed(ours.v, floatsOf(gl->readChannels(raster::ColorFormat::R32F))));
  state.SetItemsProcessed(state.iterations() * fragmentsShaded(depthCopyPass));
}

}  // namespace bench
