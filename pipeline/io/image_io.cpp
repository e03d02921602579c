#include "pipeline/io/image_io.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

#include "pipeline/io/atomic_file.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

void writeImage(const std::string& path, int w, int h, int channels, OIIO::TypeDesc type,
                const void* data, const ImageTags& tags = {}) {
  if (w <= 0 || h <= 0 || channels <= 0) throw std::runtime_error(path + ": empty image");
  writeAtomically(path, [&](const std::string& temp) {
    auto out = OIIO::ImageOutput::create(temp);
    if (!out) throw std::runtime_error(path + ": no writer (" + OIIO::geterror() + ")");
    OIIO::ImageSpec spec(w, h, channels, type);
    // The bytes are written as given: no (un)premultiplication by alpha.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    // No timestamp (OpenEXR's capDate would carry the clock): the same
    // image gives the same file bytes (docs/golden.md).
    spec.attribute("DateTime", "");
    if (type == OIIO::TypeDesc::FLOAT) spec.attribute("compression", "zip");
    for (const auto& [name, value] : tags)
      spec.attribute(name, value);
    if (!out->open(temp, spec) || !out->write_image(type, data) || !out->close()) {
      throw std::runtime_error(path + ": " + out->geterror());
    }
  });
}

template <class Image>
Image readImage(const std::string& path, OIIO::TypeDesc type) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such image file");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the stored values, not premultiplied
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw InputError(path + ": unreadable image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.width > 16384 ||
      spec.height > 16384 || spec.nchannels > 16) {
    throw InputError(path + ": image size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) +
                     " is outside 1..16384 x 1..16384 x 1..16");
  }
  image.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, type, image.pixels.data())) {
    throw InputError(path + ": corrupt image (" + in->geterror() + ")");
  }
  return image;
}

}  // namespace

void writePng(const std::string& path, const Image8& image) {
  writeImage(path, image.width, image.height, image.channels, OIIO::TypeDesc::UINT8,
             image.pixels.data());
}

void writeExr(const std::string& path, const ImageF& image, const ImageTags& tags) {
  writeImage(path, image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT,
             image.pixels.data(), tags);
}

Image8 readImage8(const std::string& path) {
  return readImage<Image8>(path, OIIO::TypeDesc::UINT8);
}

ImageF readImageF(const std::string& path) {
  return readImage<ImageF>(path, OIIO::TypeDesc::FLOAT);
}

std::string readImageTag(const std::string& path, const std::string& name) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": unreadable image (" + OIIO::geterror() + ")");
  return in->spec().get_string_attribute(name);
}

ImageRGBA readImageRGBA(const std::string& path) {
  const ImageF f = readImageF(path);
  ImageRGBA out;
  out.path = path;
  out.width = f.width;
  out.height = f.height;
  out.rgba.resize(static_cast<size_t>(f.width) * f.height * 4);
  for (size_t i = 0; i < static_cast<size_t>(f.width) * f.height; ++i) {
    const float* p = &f.pixels[i * f.channels];
    float* q = &out.rgba[i * 4];
    if (f.channels < 3) {
      q[0] = q[1] = q[2] = p[0];
      q[3] = f.channels == 2 ? p[1] : 1.0f;
    } else {
      q[0] = p[0];
      q[1] = p[1];
      q[2] = p[2];
      q[3] = f.channels >= 4 ? p[3] : 1.0f;
    }
  }
  return out;
}

}  // namespace pipeline
