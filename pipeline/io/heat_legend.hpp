// A heat map's scale bar: the ramp drawn under the image from its low to its
// high value with the values labelled, so a heat map read alone says what
// its colours mean. The labels are rendered by OpenImageIO (FreeType) as in
// sheet_labels.hpp; without the font the bar is drawn unlabelled. A view for
// people, never part of a golden.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pipeline/io/image_io.hpp"
#include "pipeline/io/sheet_labels.hpp"

namespace pipeline {

struct HeatScale {
  float lo = 0.0f, hi = 1.0f;  // as given to heatMap
  bool signed_map = false;
  std::vector<std::pair<float, std::string>> ticks;  // value in [lo, hi], its label
};

// V in [0, 1]; signed differences in [-range, range]; a decimal log scale of
// differences from 10^lo_decade to 10^hi_decade (the heat's values are
// log10 of the differences), a tick every `step` decades.
HeatScale unitScale();
HeatScale signedScale(float range);
HeatScale decadeScale(int lo_decade, int hi_decade, int step);

// `heat` (RGB) with a band under it: the ramp over the image's width (at
// least kMinScaleBarWidth, the image padded on the right), a tick under each
// labelled value and the labels below.
inline constexpr int kMinScaleBarWidth = 160;
Image8 withScaleBar(const Image8& heat, const HeatScale& scale,
                    const std::string& font = kLabelFont);

}  // namespace pipeline
