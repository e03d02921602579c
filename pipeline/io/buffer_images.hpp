// GPU buffers as images a person can look at: a colour surface as PNG
// (8-bit UNORM formats) or as float values (everything else, for EXR); depth
// as float; stencil as 8-bit; a false-colour heat map of any scalar buffer;
// a packed-bits view of integer and carry-packed buffers (every bit of every
// channel drawn as a cell); and a contact sheet of several images. Pure
// functions on pixels: writing them is image_io.hpp's job.
#pragma once

#include <string>
#include <vector>

#include "pipeline/io/image_io.hpp"
#include "raster/surface.hpp"

namespace pipeline {

bool isEightBit(raster::ColorFormat f);  // RGBA8_UNORM, R8_UNORM: stored bytes are the image
Image8 surfaceBytes(const raster::ColorSurface& s);   // 8-bit formats only
ImageF surfaceValues(const raster::ColorSurface& s);  // decoded texels, the format's channels
ImageF depthValues(const raster::DepthStencilSurface& s);
Image8 stencilBytes(const raster::DepthStencilSurface& s);

// Channel `channel` of `image` mapped linearly from [lo, hi] to a perceptual
// ramp (black - purple - orange - yellow - white); values outside saturate,
// NaN is drawn cyan. signed_map: [lo, hi] with lo < 0 < hi mapped blue - white - red.
Image8 heatMap(const ImageF& image, int channel, float lo, float hi, bool signed_map = false);

// The bits of texels [x0, x0 + w) x [y0, y0 + h): each texel becomes a cell
// of `bits` columns (most significant bit left) by `channels` rows, each bit
// a 3x3 square (white = 1, dark = 0), cells separated by a grey line.
Image8 packedBitsView(const raster::ColorSurface& s, int x0, int y0, int w, int h);

// Where contactSheet puts its cells: cell (c, r) at x = gap + c (cell_width
// + gap), y = gap + r (cell_height + gap), each cell the largest image's size.
struct SheetLayout {
  int columns = 0, rows = 0, cell_width = 0, cell_height = 0, gap = 0;
};
SheetLayout sheetLayout(const std::vector<Image8>& images, int columns, int gap = 4);

// Images side by side, `columns` per row, each padded to the largest size;
// grey images are expanded to RGB. Labels are sheet_labels.hpp's job.
Image8 contactSheet(const std::vector<Image8>& images, int columns, int gap = 4);

Image8 toRgb(const Image8& image);

}  // namespace pipeline
