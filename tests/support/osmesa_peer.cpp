#define GL_GLEXT_PROTOTYPES 1
#include "tests/support/osmesa_peer.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace peer {
namespace {

constexpr int kViewport = 16384;  // GL_MAX_VIEWPORT_DIMS of llvmpipe

GLenum glCompare(raster::CompareFunc f) {
  static const GLenum map[] = {GL_NEVER,   GL_LESS,     GL_EQUAL,  GL_LEQUAL,
                               GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
  return map[static_cast<int>(f)];
}

GLenum glBlendOpOf(raster::BlendOp op) {
  static const GLenum map[] = {GL_FUNC_ADD, GL_FUNC_SUBTRACT, GL_FUNC_REVERSE_SUBTRACT, GL_MIN,
                               GL_MAX};
  return map[static_cast<int>(op)];
}

GLenum glBlendFactorOf(raster::BlendFactor f) {
  static const GLenum map[] = {GL_ZERO,           GL_ONE,
                               GL_SRC_COLOR,      GL_ONE_MINUS_SRC_COLOR,
                               GL_DST_COLOR,      GL_ONE_MINUS_DST_COLOR,
                               GL_SRC_ALPHA,      GL_ONE_MINUS_SRC_ALPHA,
                               GL_DST_ALPHA,      GL_ONE_MINUS_DST_ALPHA,
                               GL_CONSTANT_COLOR, GL_ONE_MINUS_CONSTANT_COLOR};
  return map[static_cast<int>(f)];
}

GLenum glStencilOpOf(raster::StencilOp op) {
  static const GLenum map[] = {GL_KEEP, GL_ZERO,   GL_REPLACE,   GL_INCR,
                               GL_DECR, GL_INVERT, GL_INCR_WRAP, GL_DECR_WRAP};
  return map[static_cast<int>(op)];
}

}  // namespace

struct OsMesaPeer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> buffer;
  GLuint program = 0;
  GLuint textures[2] = {0, 0};  // units 0 and 1
};

namespace {

constexpr const char* kPassThroughVertex =
    "#version 120\nvoid main() { gl_Position = gl_Vertex; gl_FrontColor = gl_Color;\n"
    "  gl_TexCoord[0] = gl_MultiTexCoord0; gl_TexCoord[1] = gl_MultiTexCoord1; }\n";

// Compiles and links a vertex and a fragment program, and uses it.
GLuint linkProgram(const char* vs, const char* fs) {
  const GLuint program = glCreateProgram();
  for (auto [type, text] :
       {std::pair<GLenum, const char*>{GL_VERTEX_SHADER, vs}, {GL_FRAGMENT_SHADER, fs}}) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) throw std::runtime_error("OsMesaPeer: shader did not compile");
    glAttachShader(program, shader);
  }
  glLinkProgram(program);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) throw std::runtime_error("OsMesaPeer: program did not link");
  glUseProgram(program);
  return program;
}

}  // namespace

void OsMesaPeer::useFragmentProgram(const std::string& glsl) {
  impl_->program = linkProgram(kPassThroughVertex, glsl.c_str());
}

void OsMesaPeer::setUniform(const std::string& name, float value) {
  glUniform1f(uniformLocation(name), value);
}

int OsMesaPeer::uniformLocation(const std::string& name) const {
  const GLint at = glGetUniformLocation(impl_->program, name.c_str());
  if (at < 0) throw std::runtime_error("OsMesaPeer: no uniform " + name);
  return at;
}

void OsMesaPeer::setUniform(int location, const glm::vec4& value) {
  glUniform4f(location, value.x, value.y, value.z, value.w);
}

void OsMesaPeer::setUniformMatrix(const std::string& name,
                                  std::span<const float, 16> column_major) {
  glUniformMatrix4fv(uniformLocation(name), 1, GL_FALSE, column_major.data());
}

void OsMesaPeer::setSampler(const std::string& name, int unit) {
  glUniform1i(uniformLocation(name), unit);
}

void OsMesaPeer::useTexture(int width, int height, std::span<const uint8_t> rgba8, bool bilinear,
                            int unit) {
  if (rgba8.size() != static_cast<size_t>(width) * height * 4)
    throw std::runtime_error("OsMesaPeer: texel count does not match the texture's size");
  uploadTexture(width, height, GL_RGBA8, GL_UNSIGNED_BYTE, rgba8.data(), bilinear, unit);
}

void OsMesaPeer::useTexture(int width, int height, std::span<const uint16_t> rgba16f, bool bilinear,
                            int unit) {
  if (rgba16f.size() != static_cast<size_t>(width) * height * 4)
    throw std::runtime_error("OsMesaPeer: texel count does not match the texture's size");
  uploadTexture(width, height, GL_RGBA16F, GL_HALF_FLOAT, rgba16f.data(), bilinear, unit);
}

void OsMesaPeer::useTexture(int width, int height, std::span<const float> rgba32f, bool bilinear,
                            int unit) {
  if (rgba32f.size() != static_cast<size_t>(width) * height * 4)
    throw std::runtime_error("OsMesaPeer: texel count does not match the texture's size");
  uploadTexture(width, height, GL_RGBA32F, GL_FLOAT, rgba32f.data(), bilinear, unit);
}

void OsMesaPeer::uploadTexture(int width, int height, unsigned internal_format, unsigned type,
                               const void* texels, bool bilinear, int unit) {
  if (unit < 0 || unit > 1) throw std::runtime_error("OsMesaPeer: texture unit is not 0 or 1");
  GLuint& texture = impl_->textures[unit];
  if (texture == 0) glGenTextures(1, &texture);
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, GL_RGBA,
               type, texels);
  const GLint filter = bilinear ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glActiveTexture(GL_TEXTURE0);
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OsMesaPeer: texture upload failed");
}

OsMesaPeer::OsMesaPeer(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl_->ctx == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
  impl_->buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  if (width > kViewport || height > kViewport)
    throw std::runtime_error("OsMesaPeer: buffer too large");
  glViewport(-(kViewport - width) / 2, -(kViewport - height) / 2, kViewport, kViewport);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DITHER);
  glDisable(GL_LIGHTING);
  glShadeModel(GL_SMOOTH);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
}

OsMesaPeer::~OsMesaPeer() {
  if (impl_->ctx != nullptr) OSMesaDestroyContext(impl_->ctx);
}

void OsMesaPeer::clear(const uint8_t rgba[4], float depth, uint8_t stencil) {
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xff);
  glClearColor(rgba[0] / 255.0f, rgba[1] / 255.0f, rgba[2] / 255.0f, rgba[3] / 255.0f);
  glClearDepth(depth);
  glClearStencil(stencil);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

void OsMesaPeer::clearColor(const glm::vec4& rgba) {
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(rgba.r, rgba.g, rgba.b, rgba.a);
  glClear(GL_COLOR_BUFFER_BIT);
}

void OsMesaPeer::draw(const raster::PipelineState& s, std::span<const glm::vec4> clip,
                      std::span<const glm::vec4> colors, std::span<const uint32_t> indices,
                      std::span<const glm::vec4> texcoords0,
                      std::span<const glm::vec4> texcoords1) {
  const raster::DepthStencilState& d = s.depth_stencil;
  if (d.depth_test)
    glEnable(GL_DEPTH_TEST);
  else
    glDisable(GL_DEPTH_TEST);
  glDepthFunc(glCompare(d.depth_func));
  glDepthMask(d.depth_write ? GL_TRUE : GL_FALSE);
  if (s.rasterizer.depth_clamp)
    glEnable(GL_DEPTH_CLAMP);
  else
    glDisable(GL_DEPTH_CLAMP);
  if (d.stencil_test)
    glEnable(GL_STENCIL_TEST);
  else
    glDisable(GL_STENCIL_TEST);
  const raster::StencilFaceState* faces[2] = {&d.front, &d.back};
  const GLenum gl_faces[2] = {GL_FRONT, GL_BACK};
  for (int f = 0; f < 2; ++f) {
    glStencilFuncSeparate(gl_faces[f], glCompare(faces[f]->func), faces[f]->ref,
                          faces[f]->read_mask);
    glStencilOpSeparate(gl_faces[f], glStencilOpOf(faces[f]->fail),
                        glStencilOpOf(faces[f]->depth_fail), glStencilOpOf(faces[f]->pass));
    glStencilMaskSeparate(gl_faces[f], faces[f]->write_mask);
  }
  // Negated y mirrors the winding: reverse the front face to keep facing.
  glFrontFace(s.rasterizer.front_face == raster::FrontFace::CounterClockwise ? GL_CW : GL_CCW);
  if (s.rasterizer.cull == raster::CullMode::None) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(s.rasterizer.cull == raster::CullMode::Front ? GL_FRONT : GL_BACK);
  }
  const raster::BlendState& b = s.blend[0];
  if (b.enable) {
    glEnable(GL_BLEND);
    glBlendEquationSeparate(glBlendOpOf(b.color_op), glBlendOpOf(b.alpha_op));
    glBlendFuncSeparate(glBlendFactorOf(b.src_color), glBlendFactorOf(b.dst_color),
                        glBlendFactorOf(b.src_alpha), glBlendFactorOf(b.dst_alpha));
    glBlendColor(s.blend_constant[0], s.blend_constant[1], s.blend_constant[2],
                 s.blend_constant[3]);
  } else {
    glDisable(GL_BLEND);
  }
  const uint8_t m = s.color_write_mask[0];
  glColorMask((m & 1) != 0, (m & 2) != 0, (m & 4) != 0, (m & 8) != 0);
  if (s.rasterizer.scissor_enable) {
    const raster::ScissorRect& r = s.rasterizer.scissor;
    glEnable(GL_SCISSOR_TEST);
    glScissor(r.x, r.y, r.width, r.height);  // rows are not flipped (see header)
  } else {
    glDisable(GL_SCISSOR_TEST);
  }

  flipped_.resize(clip.size());
  const float sx = static_cast<float>(width_) / kViewport,
              sy = static_cast<float>(height_) / kViewport;
  for (size_t i = 0; i < clip.size(); ++i) {
    flipped_[i] = {clip[i].x * sx, -clip[i].y * sy, clip[i].z, clip[i].w};
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(4, GL_FLOAT, 0, flipped_.data());
  if (!colors.empty()) {
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_FLOAT, 0, colors.data());
  } else {
    glDisableClientState(GL_COLOR_ARRAY);
    glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
  }
  const std::span<const glm::vec4> texcoords[2] = {texcoords0, texcoords1};
  for (int unit = 0; unit < 2; ++unit) {
    if (texcoords[unit].empty()) continue;
    glClientActiveTexture(GL_TEXTURE0 + unit);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(4, GL_FLOAT, 0, texcoords[unit].data());
  }
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT,
                 indices.data());
  for (int unit = 0; unit < 2; ++unit) {
    glClientActiveTexture(GL_TEXTURE0 + unit);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  }
  glClientActiveTexture(GL_TEXTURE0);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
}

void OsMesaPeer::finish() {
  glFinish();
}

std::vector<uint8_t> OsMesaPeer::readColor() const {
  std::vector<uint8_t> px(static_cast<size_t>(width_) * height_ * 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  return px;  // GL row r is raster row r (y negated on input)
}

void OsMesaPeer::useHalfTarget() {
  attachFloatTargets(1, GL_RGBA16F);
}

namespace {

struct GlFormat {
  GLenum internal, format, type;
  int channels;
};

GlFormat glFormatOf(raster::ColorFormat f) {
  switch (f) {
    case raster::ColorFormat::RGBA32F:
      return {GL_RGBA32F, GL_RGBA, GL_FLOAT, 4};
    case raster::ColorFormat::R32F:
      return {GL_R32F, GL_RED, GL_FLOAT, 1};
    case raster::ColorFormat::RGBA16F:
      return {GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, 4};
    case raster::ColorFormat::RG16F:
      return {GL_RG16F, GL_RG, GL_HALF_FLOAT, 2};
    case raster::ColorFormat::R16_UNORM:
      return {GL_R16, GL_RED, GL_UNSIGNED_SHORT, 1};
    case raster::ColorFormat::R8_UNORM:
      return {GL_R8, GL_RED, GL_UNSIGNED_BYTE, 1};
    case raster::ColorFormat::RGBA8_UNORM:
      return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, 4};
    default:
      throw std::runtime_error("OsMesaPeer: no GL target for this format");
  }
}

}  // namespace

void OsMesaPeer::useTarget(raster::ColorFormat format) {
  attachFloatTargets(1, glFormatOf(format).internal);
}

std::vector<uint32_t> OsMesaPeer::readChannels(raster::ColorFormat format) const {
  const GlFormat g = glFormatOf(format);
  const size_t n = static_cast<size_t>(width_) * height_ * g.channels;
  std::vector<uint32_t> bits(n);
  if (g.type == GL_FLOAT) {
    glReadPixels(0, 0, width_, height_, g.format, g.type, bits.data());
    return bits;
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (g.type == GL_UNSIGNED_BYTE) {
    std::vector<uint8_t> bytes(n);
    glReadPixels(0, 0, width_, height_, g.format, g.type, bytes.data());
    for (size_t i = 0; i < n; ++i)
      bits[i] = bytes[i];
    return bits;
  }
  std::vector<uint16_t> codes(n);
  glReadPixels(0, 0, width_, height_, g.format, g.type, codes.data());
  for (size_t i = 0; i < n; ++i)
    bits[i] = codes[i];
  return bits;
}

void OsMesaPeer::useFloatTarget(int count) {
  attachFloatTargets(count, GL_RGBA32F);
}

void OsMesaPeer::attachFloatTargets(int count, unsigned internal_format) {
  GLuint fbo = 0, depth = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  GLenum buffers[8];
  for (int i = 0; i < count; ++i) {
    GLuint color = 0;
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, internal_format, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_RENDERBUFFER, color);
    buffers[i] = GL_COLOR_ATTACHMENT0 + i;
  }
  glDrawBuffers(count, buffers);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width_, height_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("OsMesaPeer: float framebuffer incomplete");
  }
  glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
  glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);
  if (count > 1) {
    const std::string fs = "#version 120\nvoid main() {\n" + [count] {
      std::string body;
      for (int i = 0; i < count; ++i)
        body += "  gl_FragData[" + std::to_string(i) + "] = gl_Color;\n";
      return body;
    }() + "}\n";
    impl_->program = linkProgram(kPassThroughVertex, fs.c_str());
  }
}

std::vector<float> OsMesaPeer::readColorFloat() const {
  std::vector<float> px(static_cast<size_t>(width_) * height_ * 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, px.data());
  return px;
}

std::vector<uint16_t> OsMesaPeer::readColorHalf() const {
  std::vector<uint16_t> px(static_cast<size_t>(width_) * height_ * 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_HALF_FLOAT, px.data());
  return px;
}

std::vector<uint32_t> OsMesaPeer::readDepth24() const {
  std::vector<uint32_t> px(static_cast<size_t>(width_) * height_);
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, px.data());
  for (uint32_t& v : px)
    v >>= 8;  // 24-bit value replicated into 32 bits: keep the top 24
  return px;
}

std::vector<uint8_t> OsMesaPeer::readStencil() const {
  std::vector<uint8_t> px(static_cast<size_t>(width_) * height_);
  glReadPixels(0, 0, width_, height_, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, px.data());
  return px;
}

}  // namespace peer
