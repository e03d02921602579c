#include "pipeline/netpbm_image.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pipeline {
namespace {

void writeAtomically(const std::string& path, const std::string& header,
                     const std::vector<uint8_t>& payload) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << header;
    out.write(reinterpret_cast<const char*>(payload.data()),
              static_cast<std::streamsize>(payload.size()));
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

}  // namespace

void writePpmFromRgba(const std::string& path, int width, int height,
                      std::span<const uint8_t> rgba) {
  std::vector<uint8_t> rgb;
  rgb.reserve(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i + 3 < rgba.size(); i += 4)
    rgb.insert(rgb.end(), &rgba[i], &rgba[i] + 3);
  writeAtomically(path, "P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n",
                  rgb);
}

void writePgm(const std::string& path, int width, int height, std::span<const uint8_t> gray) {
  writeAtomically(path, "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n",
                  std::vector<uint8_t>(gray.begin(), gray.end()));
}

}  // namespace pipeline
