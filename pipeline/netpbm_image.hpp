// Binary PPM (RGB8) and PGM (gray8) writers, the stop-gap image output until
// the OpenImageIO writer of the scene/CLI issue. Each file is written to a
// temporary name and renamed, so an existing good file is never half-replaced.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace pipeline {

// rgba: width*height*4 bytes, row 0 at the top; alpha is dropped.
void writePpmFromRgba(const std::string& path, int width, int height,
                      std::span<const uint8_t> rgba);
void writePgm(const std::string& path, int width, int height, std::span<const uint8_t> gray);

}  // namespace pipeline
