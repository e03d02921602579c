// Golden images: the exact bytes of a frame's buffers, approved once and
// compared to the bit on every machine, compiler and thread count.
//
// A golden NAME in folder DIR is DIR/NAME.json (per buffer: name, format,
// size, channels, the precision model it was made under, and the FNV-1a-64
// hash of all of these and the bytes) and DIR/NAME/ (per buffer BUFFER.png, a
// preview, and for buffers that are not 8-bit, BUFFER.exr, the exact values).
// checkGolden first verifies each stored file against its hash (an edited
// image or hash is a corrupt golden), then compares hashes and, on a
// mismatch, uses the stored values to report the first differing pixel, the count of differing
// pixels and the largest difference per channel, and writes actual, expected, diff and heat map
// images. Goldens are only written by writeGolden (an explicit update).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "raster/precision_model.hpp"
#include "raster/surface.hpp"

namespace pipeline {

struct RenderResult;

enum class ElementType : uint8_t { U8, U16, I16, F16, F32, U32, I8 };

struct GoldenBuffer {
  std::string name;
  std::string format;  // raster format name, or D24_KEY / D32F_KEY / S8
  int width = 0, height = 0, channels = 0;
  ElementType type = ElementType::U8;
  std::string model;           // raster::describe() of the precision model
  std::vector<uint8_t> bytes;  // row-major, row 0 at the top, little-endian elements

  uint64_t hash() const;                          // over format, size, channels, model and bytes
  double value(size_t pixel, int channel) const;  // decoded, for diffs
};

GoldenBuffer goldenBuffer(const std::string& name, const raster::ColorSurface& surface,
                          const raster::PrecisionModel& model = raster::referenceModel());
// A frame: its lit image ("lit"), every light's V ("V0", "V1", ...) and
// any per-sample direct light a technique wrote ("direct0", ...).
// `model`: the device's arithmetic, which each buffer records.
std::vector<GoldenBuffer> goldenBuffers(
    const RenderResult& frame, const raster::PrecisionModel& model = raster::referenceModel());

struct GoldenCheck {
  enum class Status { Match, Mismatch, Missing, Corrupt };
  Status status = Status::Match;
  std::vector<std::string> messages;  // one per problem, each naming NAME/BUFFER
  std::string summary() const;        // the messages, one per line
};

// Compares `buffers` with DIR/NAME; on a mismatch writes
// REPORT_DIR/NAME/BUFFER.{actual,expected,diff,heat}.png (report_dir "" =
// write nothing). Never writes into dir.
GoldenCheck checkGolden(const std::string& dir, const std::string& name,
                        const std::vector<GoldenBuffer>& buffers, const std::string& report_dir);

// Writes DIR/NAME.json and DIR/NAME/ (atomically per file; stale buffer
// files of NAME removed). `recipe` is stored as is (how the frame is made).
// Returns what changed, one line per buffer ("" when nothing did).
std::string writeGolden(const std::string& dir, const std::string& name,
                        const std::vector<GoldenBuffer>& buffers,
                        const nlohmann::json& recipe = nullptr);

// Updating goldens is refused when the environment says CI (CI=true) unless forced.
bool goldenUpdateAllowed(bool force);

}  // namespace pipeline
