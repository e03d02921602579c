#include "bench/resolve_textured.hpp"

#include <algorithm>
#include <cstring>
#include <span>

namespace bench {
namespace {

std::vector<raster::ColorSurface> resolveTextures() {
  std::vector<raster::ColorSurface> textures;
  for (int k = 0; k < 2; ++k) {
    textures.emplace_back(kTextureSize, kTextureSize, raster::ColorFormat::RGBA8_UNORM);
    const std::vector<uint8_t> texels = resolveTexels(k);
    for (int y = 0; y < kTextureSize; ++y)
      std::memcpy(textures[k].row(y), texels.data() + static_cast<size_t>(y) * kTextureSize * 4,
                  kTextureSize * 4);
  }
  return textures;
}

}  // namespace

ResolveTexturedPass::ResolveTexturedPass()
    : textures_(resolveTextures()),
      light_(raster::Texture::tex2D(textures_[0])),
      albedo_(raster::Texture::tex2D(textures_[1])) {}

void ResolveTexturedPass::draw(raster::Device& d) {
  raster::Framebuffer fb;
  fb.color[0] = &out_;
  const raster::PipelineState s;
  const ResolveTextured fs{&light_, &albedo_};
  d.draw(fb, s, std::span<const shaders::LitVertex>(quad_.vertices),
         std::span<const uint32_t>(quad_.indices), shaders::LitVertexProgram{}, fs);
}

bool ResolveTexturedPass::drew() const {
  const uint8_t* mid = out_.row(kResolveSize / 2);
  return !std::all_of(mid, mid + 4 * kResolveSize, [](uint8_t b) { return b == 0; });
}

}  // namespace bench
