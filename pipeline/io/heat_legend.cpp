#include "pipeline/io/heat_legend.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "pipeline/io/buffer_images.hpp"

namespace pipeline {

namespace {

constexpr uint8_t kBand = 24;  // sheet_labels.cpp's band grey
constexpr int kGap = 3, kStrip = 10, kTick = 3, kFont = 11;

std::string decade(int d) {
  if (d == 0) return "1";
  return "1e" + std::to_string(d);
}

// x of value v on a bar of `width` pixels.
int tickX(const HeatScale& s, float v, int width) {
  const float t = s.hi > s.lo ? std::clamp((v - s.lo) / (s.hi - s.lo), 0.0f, 1.0f) : 0.5f;
  return std::min(width - 1, static_cast<int>(std::lround(t * static_cast<float>(width - 1))));
}

void drawLabels(Image8& out, const HeatScale& s, int y, const std::string& font) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(out.width, out.height, 3, OIIO::TypeDesc::UINT8),
                     out.pixels.data());
  const float white[3] = {1.0f, 1.0f, 1.0f};
  for (size_t k = 0; k < s.ticks.size(); ++k) {
    const int x = tickX(s, s.ticks[k].first, out.width);
    // The end labels lean inwards so they stay on the image.
    const auto align = k == 0 && x < out.width / 8     ? OIIO::ImageBufAlgo::TextAlignX::Left
                       : x > out.width - out.width / 8 ? OIIO::ImageBufAlgo::TextAlignX::Right
                                                       : OIIO::ImageBufAlgo::TextAlignX::Center;
    if (!OIIO::ImageBufAlgo::render_text(buf, x, y, s.ticks[k].second, kFont, font, white, align,
                                         OIIO::ImageBufAlgo::TextAlignY::Top)) {
      return;  // no font: the bar stays unlabelled
    }
  }
}

}  // namespace

HeatScale unitScale() {
  return {0.0f, 1.0f, false, {{0.0f, "0"}, {0.5f, "0.5"}, {1.0f, "1"}}};
}

HeatScale signedScale(float range) {
  char lo[32], hi[32];
  std::snprintf(lo, sizeof lo, "-%g", static_cast<double>(range));
  std::snprintf(hi, sizeof hi, "+%g", static_cast<double>(range));
  return {-range, range, true, {{-range, lo}, {0.0f, "0"}, {range, hi}}};
}

HeatScale decadeScale(int lo_decade, int hi_decade, int step) {
  HeatScale s{static_cast<float>(lo_decade), static_cast<float>(hi_decade), false, {}};
  for (int d = lo_decade; d <= hi_decade; d += step)
    s.ticks.emplace_back(static_cast<float>(d), decade(d));
  return s;
}

Image8 withScaleBar(const Image8& heat, const HeatScale& scale, const std::string& font) {
  const Image8 rgb = toRgb(heat);
  const int w = std::max(rgb.width, kMinScaleBarWidth);
  const int strip_y = rgb.height + kGap, label_y = strip_y + kStrip + kTick + 1;
  Image8 out{w, label_y + kFont + 4, 3, {}};
  out.pixels.assign(static_cast<size_t>(out.width) * out.height * 3, kBand);
  for (int y = 0; y < rgb.height; ++y) {
    std::memcpy(&out.pixels[static_cast<size_t>(y) * w * 3],
                &rgb.pixels[static_cast<size_t>(y) * rgb.width * 3],
                static_cast<size_t>(rgb.width) * 3);
  }
  ImageF ramp{w, 1, 1, std::vector<float>(static_cast<size_t>(w))};
  for (int x = 0; x < w; ++x)
    ramp.pixels[x] = scale.lo + (scale.hi - scale.lo) * static_cast<float>(x) /
                                    static_cast<float>(std::max(w - 1, 1));
  const Image8 row = heatMap(ramp, 0, scale.lo, scale.hi, scale.signed_map);
  for (int y = strip_y; y < strip_y + kStrip; ++y)
    std::memcpy(&out.pixels[static_cast<size_t>(y) * w * 3], row.pixels.data(),
                static_cast<size_t>(w) * 3);
  for (const auto& [value, label] : scale.ticks) {
    const int x = tickX(scale, value, w);
    for (int y = strip_y + kStrip; y < strip_y + kStrip + kTick; ++y)
      std::memset(&out.pixels[(static_cast<size_t>(y) * w + x) * 3], 255, 3);
  }
  drawLabels(out, scale, label_y, font);
  return out;
}

}  // namespace pipeline
