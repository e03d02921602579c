// A contact sheet with its labels drawn on it: a band above the cells with
// each column's name and a band to their left with each row's meaning, so
// the picture says what it shows without a legend in another file. The
// text is rendered by OpenImageIO (FreeType) in DejaVu Sans from Debian's
// fonts-dejavu-core. Not part of any golden: FreeType's rasterisation is
// not pinned.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/io/image_io.hpp"

namespace pipeline {

inline constexpr const char* kLabelFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct SheetLabels {
  std::vector<std::string> columns;  // one per column, left to right
  std::vector<std::string> rows;     // one per row, top to bottom; '\n' breaks a line
};

// contactSheet(images, columns, gap) grown by the two bands, the labels
// drawn in white, each centred on its column or row; the font size follows
// the cell size (a fourteenth of its width, 11 to 32 pixels). nullopt when
// the font cannot be loaded.
std::optional<Image8> labeledContactSheet(const std::vector<Image8>& images, int columns,
                                          const SheetLabels& labels, int gap = 4,
                                          const std::string& font = kLabelFont);

}  // namespace pipeline
