// Image files through OpenImageIO: PNG for 8-bit images, OpenEXR for float
// buffers (V, counters, depth), any format OIIO reads for inputs (light
// emission, material textures). Every output goes through writeAtomically
// (atomic_file.hpp). Pixels are row-major, row 0 at the top, channels
// interleaved.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct Image8 {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> pixels;
};

struct ImageF {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;
};

// String attributes of an EXR header (name, value), such as the frame id.
using ImageTags = std::vector<std::pair<std::string, std::string>>;

void writePng(const std::string& path, const Image8& image);
void writeExr(const std::string& path, const ImageF& image, const ImageTags& tags = {});

// Reading (InputError when missing or unreadable).
Image8 readImage8(const std::string& path);
ImageF readImageF(const std::string& path);
// The string attribute `name` of an image file's header; empty when absent
// (files of other programs, or of penumbra before it wrote one).
std::string readImageTag(const std::string& path, const std::string& name);
// As RGBA (grey replicated, alpha 1 when absent), for textures.
ImageRGBA readImageRGBA(const std::string& path);

}  // namespace pipeline
