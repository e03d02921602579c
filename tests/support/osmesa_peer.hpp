// Mesa's llvmpipe, through OSMesa, as the peer rasterizer the tests and the
// bench compare raster/ with. It draws clip-space triangle lists with
// identity matrices (so both sides see the same vertices), with the depth and
// stencil state of raster::PipelineState mapped to GL, and reads the buffers
// back top row first, as raster stores them.
//
// The one convention mapped here: llvmpipe (in an OSMesa window framebuffer)
// includes the edges at the smallest window y and x in GL's y-up window
// coordinates, while raster's top-left rule includes the smallest y and x in
// its y-down coordinates. Feeding GL the clip-space y negated (and the front
// face reversed, since negating y mirrors the winding) makes GL's window
// coordinates numerically equal to raster's, so GL's row r is raster's row r
// and both rules pick the same edges (docs/precision.md, "The peer").
//
// The second: llvmpipe has no guard band; it clips every triangle that leaves
// the viewport, in float, which moves the clipped edges by rounding. The peer
// therefore draws into a 16384 x 16384 viewport centred on the buffer, with
// clip x and y scaled by width/16384 and height/16384: for power-of-two sizes
// the scaling is exact and the window coordinates equal raster's, so only
// triangles reaching 8000 pixels past the buffer are clipped by GL.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/format.hpp"
#include "raster/state.hpp"

namespace peer {

class OsMesaPeer {
 public:
  // A context with an RGBA8 colour buffer and a D24S8 depth-stencil buffer.
  OsMesaPeer(int width, int height);
  ~OsMesaPeer();

  void clear(const uint8_t rgba[4], float depth, uint8_t stencil);
  // The colour buffer alone, to any float value (a float target's clear).
  void clearColor(const glm::vec4& rgba);
  // Draws with the state's depth (and depth clamp), stencil, cull, colour
  // mask and target 0's blend state (viewport =
  // whole buffer). colors: one RGBA per vertex (empty means white).
  // texcoords: up to two more vec4 per vertex, unclamped, the programs'
  // gl_TexCoord[0] and gl_TexCoord[1] (eight varyings with the colour's four
  // left over; empty spans are not sent).
  void draw(const raster::PipelineState& state, std::span<const glm::vec4> clip,
            std::span<const glm::vec4> colors, std::span<const uint32_t> indices,
            std::span<const glm::vec4> texcoords0 = {}, std::span<const glm::vec4> texcoords1 = {});
  void finish();

  // Renders into `count` RGBA32F colour attachments of a framebuffer object
  // (with its own D24S8) from now on; with count > 1 a GLSL program writes
  // the vertex colour to every attachment.
  void useFloatTarget(int count = 1);
  // The same with RGBA16F attachments (GL_RGBA16F renderbuffers).
  void useHalfTarget();
  // One colour attachment of any of raster's float, half and UNORM formats
  // (GL_RGBA32F, GL_R32F, GL_RGBA16F, GL_RG16F, GL_R16, GL_R8, GL_RGBA8),
  // and its stored channels read back as their bits (32-bit floats, half
  // codes, UNORM values), width*height*channels.
  void useTarget(raster::ColorFormat format);
  std::vector<uint32_t> readChannels(raster::ColorFormat format) const;
  // A GLSL 1.20 fragment program for the draws from now on (the vertex
  // program passes the position and the colour through); its float
  // uniforms set by name.
  void useFragmentProgram(const std::string& glsl);
  void setUniform(const std::string& name, float value);
  // A uniform's location (looked up once, for uniforms set per draw), a
  // vec4 set through it, and a column-major mat4 set by name.
  int uniformLocation(const std::string& name) const;
  void setUniform(int location, const glm::vec4& value);
  void setUniformMatrix(const std::string& name, std::span<const float, 16> column_major);
  // A 2D texture on unit 0 or 1 (the programs' sampler uniforms default to
  // unit 0; setSampler points one at unit 1): one level, clamp to edge,
  // nearest or bilinear, texel (i, j) at s = (i + 1/2) / width,
  // t = (j + 1/2) / height as raster stores it (row 0 first). RGBA8 bytes,
  // RGBA16F half codes, or RGBA32F floats.
  void useTexture(int width, int height, std::span<const uint8_t> rgba8, bool bilinear,
                  int unit = 0);
  void useTexture(int width, int height, std::span<const uint16_t> rgba16f, bool bilinear,
                  int unit = 0);
  void useTexture(int width, int height, std::span<const float> rgba32f, bool bilinear,
                  int unit = 0);
  // The current program's sampler uniform `name` reads texture unit `unit`.
  void setSampler(const std::string& name, int unit);
  std::vector<uint8_t> readColor() const;       // RGBA8, width*height*4
  std::vector<float> readColorFloat() const;    // RGBA32F, width*height*4
  std::vector<uint16_t> readColorHalf() const;  // a half target's codes, width*height*4
  std::vector<uint32_t> readDepth24() const;    // D24 values
  std::vector<uint8_t> readStencil() const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  void attachFloatTargets(int count, unsigned internal_format);
  void uploadTexture(int width, int height, unsigned internal_format, unsigned type,
                     const void* texels, bool bilinear, int unit);
  std::unique_ptr<Impl> impl_;
  std::vector<glm::vec4> flipped_;
  int width_, height_;
};

}  // namespace peer
