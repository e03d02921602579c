#include "pipeline/io/sheet_labels.hpp"

#include <algorithm>
#include <cstring>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "pipeline/io/buffer_images.hpp"

namespace pipeline {

namespace {

constexpr uint8_t kBand = 24;  // the bands' grey, darker than the sheet's 40

// The widest line of any row label, in pixels; -1 when the font fails.
int rowLabelWidth(const SheetLabels& labels, int size, const std::string& font) {
  const OIIO::ROI probe = OIIO::ImageBufAlgo::text_size("Mg", size, font);
  if (!probe.defined()) return -1;
  int widest = 0;
  for (const std::string& row : labels.rows) {
    if (row.empty()) continue;
    const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(row, size, font);
    if (!r.defined()) return -1;
    widest = std::max(widest, r.width());
  }
  return widest;
}

void copyInto(Image8& dst, const Image8& src, int ox, int oy) {
  for (int y = 0; y < src.height; ++y) {
    std::memcpy(&dst.pixels[(static_cast<size_t>(oy + y) * dst.width + ox) * 3],
                &src.pixels[static_cast<size_t>(y) * src.width * 3],
                static_cast<size_t>(src.width) * 3);
  }
}

}  // namespace

std::optional<Image8> labeledContactSheet(const std::vector<Image8>& images, int columns,
                                          const SheetLabels& labels, int gap,
                                          const std::string& font) {
  const SheetLayout l = sheetLayout(images, columns, gap);
  const Image8 sheet = contactSheet(images, columns, gap);
  const int size = std::clamp(l.cell_width / 14, 11, 32);
  const int widest = rowLabelWidth(labels, size, font);
  if (widest < 0) return std::nullopt;
  const int left = widest > 0 ? widest + 2 * size : 0;
  const int top = 2 * size;
  Image8 out{sheet.width + left, sheet.height + top, 3, {}};
  out.pixels.assign(static_cast<size_t>(out.width) * out.height * 3, kBand);
  copyInto(out, sheet, left, top);

  OIIO::ImageBuf buf(OIIO::ImageSpec(out.width, out.height, 3, OIIO::TypeDesc::UINT8),
                     out.pixels.data());
  const float white[3] = {1.0f, 1.0f, 1.0f};
  bool drawn = true;
  for (int c = 0; c < l.columns && c < static_cast<int>(labels.columns.size()); ++c) {
    if (labels.columns[c].empty()) continue;
    const int x = left + gap + c * (l.cell_width + gap) + l.cell_width / 2;
    drawn &= OIIO::ImageBufAlgo::render_text(buf, x, top / 2, labels.columns[c], size, font, white,
                                             OIIO::ImageBufAlgo::TextAlignX::Center,
                                             OIIO::ImageBufAlgo::TextAlignY::Center);
  }
  for (int r = 0; r < l.rows && r < static_cast<int>(labels.rows.size()); ++r) {
    if (labels.rows[r].empty()) continue;
    const int y = top + gap + r * (l.cell_height + gap) + l.cell_height / 2;
    drawn &= OIIO::ImageBufAlgo::render_text(buf, left / 2, y, labels.rows[r], size, font, white,
                                             OIIO::ImageBufAlgo::TextAlignX::Center,
                                             OIIO::ImageBufAlgo::TextAlignY::Center);
  }
  if (!drawn) return std::nullopt;
  return out;
}

}  // namespace pipeline
