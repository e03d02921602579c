#include "pipeline/golden/golden.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <OpenImageIO/imageio.h>

#include "pipeline/frame/render.hpp"
#include "pipeline/golden/fnv1a.hpp"
#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/heat_legend.hpp"
#include "pipeline/io/image_io.hpp"
#include "raster/convert.hpp"
#include "raster/format.hpp"

namespace pipeline {
namespace {

constexpr const char* kTypeNames[] = {"u8", "u16", "i16", "f16", "f32", "u32", "i8"};

int elementBytes(ElementType t) {
  switch (t) {
    case ElementType::U8:
    case ElementType::I8:
      return 1;
    case ElementType::U16:
    case ElementType::I16:
    case ElementType::F16:
      return 2;
    case ElementType::F32:
    case ElementType::U32:
      return 4;
  }
  return 1;
}

ElementType elementType(raster::ColorFormat f) {
  const raster::FormatInfo info = raster::formatInfo(f);
  switch (info.kind) {
    case raster::ChannelKind::Unorm:
      return info.bits == 8 ? ElementType::U8 : ElementType::U16;
    case raster::ChannelKind::Sint:
      return info.bits == 8 ? ElementType::I8 : ElementType::I16;
    case raster::ChannelKind::Uint:
      return ElementType::U32;
    case raster::ChannelKind::Half:
      return ElementType::F16;
    case raster::ChannelKind::Float:
      return ElementType::F32;
  }
  return ElementType::U8;
}

std::string hex(uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string dataFile(const GoldenBuffer& b) {
  return b.name + (b.type == ElementType::U8 ? ".png" : ".exr");
}

// The values as an image: U8 as bytes (exact PNG); U16 as 16-bit PNG; the
// rest as EXR: float (exact for f16, f32, i16 and i8) or uint (u32).
void writeData(const std::string& path, const GoldenBuffer& b) {
  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  std::vector<float> floats;
  const void* data = b.bytes.data();
  if (b.type == ElementType::U8) {
    type = OIIO::TypeDesc::UINT8;
  } else if (b.type == ElementType::U16) {
    type = OIIO::TypeDesc::UINT16;
  } else if (b.type == ElementType::U32) {
    type = OIIO::TypeDesc::UINT32;
  } else {
    const size_t n = b.bytes.size() / elementBytes(b.type);
    floats.resize(n);
    for (size_t i = 0; i < n; ++i)
      floats[i] = static_cast<float>(b.value(i / b.channels, static_cast<int>(i % b.channels)));
    data = floats.data();
  }
  writeAtomically(path, [&](const std::string& temp) {
    auto out = OIIO::ImageOutput::create(temp);
    OIIO::ImageSpec spec(b.width, b.height, b.channels, type);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("DateTime", "");  // no timestamp: the same values, the same bytes
    if (type != OIIO::TypeDesc::UINT8) spec.attribute("compression", "zip");
    if (!out || !out->open(temp, spec) || !out->write_image(type, data) || !out->close()) {
      throw std::runtime_error(path + ": cannot write (" +
                               (out ? out->geterror() : OIIO::geterror()) + ")");
    }
  });
}

// Reads the stored values back into bytes of b's layout; false if unreadable.
bool readData(const std::string& path, GoldenBuffer& b) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return false;
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width != b.width || spec.height != b.height || spec.nchannels != b.channels)
    return false;
  const size_t n = static_cast<size_t>(b.width) * b.height * b.channels;
  b.bytes.resize(n * elementBytes(b.type));
  switch (b.type) {
    case ElementType::U8:
      return in->read_image(0, 0, 0, b.channels, OIIO::TypeDesc::UINT8, b.bytes.data());
    case ElementType::U16:
      return in->read_image(0, 0, 0, b.channels, OIIO::TypeDesc::UINT16, b.bytes.data());
    case ElementType::U32:
      return in->read_image(0, 0, 0, b.channels, OIIO::TypeDesc::UINT32, b.bytes.data());
    default:
      break;
  }
  std::vector<float> f(n);
  if (!in->read_image(0, 0, 0, b.channels, OIIO::TypeDesc::FLOAT, f.data())) return false;
  for (size_t i = 0; i < n; ++i) {
    uint8_t* p = &b.bytes[i * elementBytes(b.type)];
    if (b.type == ElementType::F32) {
      std::memcpy(p, &f[i], 4);
    } else if (b.type == ElementType::I16) {
      const int16_t v = static_cast<int16_t>(f[i]);
      std::memcpy(p, &v, 2);
    } else if (b.type == ElementType::I8) {
      *p = static_cast<uint8_t>(static_cast<int8_t>(f[i]));
    } else {  // F16: every half is a float, so this is exact
      const uint16_t h = raster::halfFromFloat(f[i], raster::HalfRounding::NearestEven);
      std::memcpy(p, &h, 2);
    }
  }
  return true;
}

// A view for people: 8-bit buffers as they are, others as a heat map of
// channel 0 over its range [lo, hi]. The stored golden keeps this plain
// form (no text: FreeType's glyphs are not pinned, and an update on
// another machine would rewrite every preview).
struct Preview {
  Image8 image;
  float lo = 0.0f, hi = 0.0f;
};

Preview preview(const GoldenBuffer& b) {
  if (b.type == ElementType::U8) return {Image8{b.width, b.height, b.channels, b.bytes}};
  ImageF f{b.width, b.height, 1, {}};
  const size_t n = static_cast<size_t>(b.width) * b.height;
  f.pixels.resize(n);
  float lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    f.pixels[i] = static_cast<float>(b.value(i, 0));
    if (std::isfinite(f.pixels[i])) {
      lo = std::min(lo, f.pixels[i]);
      hi = std::max(hi, f.pixels[i]);
    }
  }
  if (!(lo <= hi)) lo = hi = 0.0f;
  return {heatMap(f, 0, lo, hi), lo, hi};
}

// The report's form: a heat map with its range drawn under it.
Image8 reportPreview(const GoldenBuffer& b) {
  const Preview p = preview(b);
  if (b.type == ElementType::U8) return p.image;
  char low[32], high[32];
  std::snprintf(low, sizeof low, "%.6g", static_cast<double>(p.lo));
  std::snprintf(high, sizeof high, "%.6g", static_cast<double>(p.hi));
  return withScaleBar(p.image, HeatScale{p.lo, p.hi, false, {{p.lo, low}, {p.hi, high}}});
}

// The differences on one fixed decimal log scale, 1e-9 (and below) to 1e3
// (and above), so one colour means one size of difference in every report;
// pixels of equal bytes grey. `worst` holds each pixel's largest difference
// (0 for equal bytes, or for bytes of equal value such as -0 and +0).
Image8 differenceHeat(const ImageF& worst, const Image8& differs) {
  constexpr int kLo = -9, kHi = 3;
  ImageF decades = worst;
  for (float& d : decades.pixels)
    d = d > 0.0f ? std::log10(d) : static_cast<float>(kLo);  // display only, not a result
  Image8 heat = heatMap(decades, 0, static_cast<float>(kLo), static_cast<float>(kHi));
  for (size_t i = 0; i < differs.pixels.size(); ++i)
    if (differs.pixels[i] == 0) std::memset(&heat.pixels[i * 3], 64, 3);
  return withScaleBar(heat, decadeScale(kLo, kHi, 3));
}

bool integerType(ElementType t) {
  return t != ElementType::F16 && t != ElementType::F32;
}

// Integers in full, floats to 9 significant digits (enough for every float).
std::string number(double v, bool integer) {
  std::ostringstream s;
  if (integer && std::isfinite(v)) {
    s << static_cast<long long>(v);
  } else {
    s.precision(9);
    s << v;
  }
  return s.str();
}

std::string pixelValue(const GoldenBuffer& b, size_t pixel) {
  std::string s = "(";
  for (int c = 0; c < b.channels; ++c)
    s += (c ? ", " : "") + number(b.value(pixel, c), integerType(b.type));
  return s + ")";
}

// Compares two buffers of one layout: the report line, and the diff images.
std::string describeDiff(const std::string& name, const GoldenBuffer& expected,
                         const GoldenBuffer& actual, const std::string& report_dir) {
  const size_t n = static_cast<size_t>(actual.width) * actual.height;
  size_t count = 0, first = n;
  std::vector<double> max_diff(actual.channels, 0.0);
  ImageF heat{actual.width, actual.height, 1, std::vector<float>(n, 0.0f)};
  Image8 mask{actual.width, actual.height, 1, std::vector<uint8_t>(n, 0)};
  const int eb = elementBytes(actual.type) * actual.channels;
  for (size_t i = 0; i < n; ++i) {
    if (std::memcmp(&actual.bytes[i * eb], &expected.bytes[i * eb], eb) == 0) continue;
    ++count;
    if (first == n) first = i;
    mask.pixels[i] = 255;
    double worst = 0.0;
    for (int c = 0; c < actual.channels; ++c) {
      const double a = actual.value(i, c), e = expected.value(i, c);
      const double d = a == e ? 0.0 : std::isnan(a - e) ? INFINITY : std::fabs(a - e);
      max_diff[c] = std::max(max_diff[c], d);
      worst = std::max(worst, d);
    }
    heat.pixels[i] = static_cast<float>(worst);
  }
  std::ostringstream s;
  s.precision(9);
  s << name << "/" << actual.name << ": " << count << " of " << n << " pixels differ";
  if (first < n) {
    s << "; first at (" << first % actual.width << ", " << first / actual.width << "): expected "
      << pixelValue(expected, first) << ", actual " << pixelValue(actual, first)
      << "; largest difference per channel (";
    for (int c = 0; c < actual.channels; ++c)
      s << (c ? ", " : "") << number(max_diff[c], integerType(actual.type));
    s << ")";
  }
  if (!report_dir.empty()) {
    const std::string dir = report_dir + "/" + name;
    std::filesystem::create_directories(dir);
    const std::string base = dir + "/" + actual.name;
    writePng(base + ".actual.png", reportPreview(actual));
    writePng(base + ".expected.png", reportPreview(expected));
    writePng(base + ".diff.png", mask);
    writePng(base + ".heat.png", differenceHeat(heat, mask));
    s << "; images in " << dir;
  }
  return s.str();
}

nlohmann::json header(const GoldenBuffer& b) {
  return {{"name", b.name},         {"format", b.format},
          {"width", b.width},       {"height", b.height},
          {"channels", b.channels}, {"type", kTypeNames[static_cast<int>(b.type)]},
          {"model", b.model},       {"hash", hex(b.hash())},
          {"file", dataFile(b)}};
}

// The buffer a golden's entry describes, its values read from its stored
// file; false when the entry is incomplete, the file is missing or
// unreadable, or its values do not hash to the entry's hash.
bool readStored(const std::string& folder, const nlohmann::json& entry, GoldenBuffer& stored) {
  try {
    stored.name = entry.at("name").get<std::string>();
    stored.format = entry.at("format").get<std::string>();
    stored.width = entry.at("width").get<int>();
    stored.height = entry.at("height").get<int>();
    stored.channels = entry.at("channels").get<int>();
    stored.model = entry.at("model").get<std::string>();
    const std::string type = entry.at("type").get<std::string>();
    const auto* t = std::find(std::begin(kTypeNames), std::end(kTypeNames), type);
    if (t == std::end(kTypeNames)) return false;
    stored.type = static_cast<ElementType>(t - std::begin(kTypeNames));
    const std::string file = folder + "/" + entry.value("file", dataFile(stored));
    return readData(file, stored) && hex(stored.hash()) == entry.at("hash").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

}  // namespace

uint64_t GoldenBuffer::hash() const {
  uint64_t h = fnv1a(format.data(), format.size() + 1);
  const int32_t dims[4] = {width, height, channels, static_cast<int32_t>(type)};
  h = fnv1a(dims, sizeof dims, h);
  h = fnv1a(model.data(), model.size() + 1, h);
  return fnv1a(bytes.data(), bytes.size(), h);
}

double GoldenBuffer::value(size_t pixel, int channel) const {
  const uint8_t* p = &bytes[(pixel * channels + channel) * elementBytes(type)];
  switch (type) {
    case ElementType::U8:
      return *p;
    case ElementType::U16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case ElementType::I16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case ElementType::I8:
      return static_cast<int8_t>(*p);
    case ElementType::F16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return raster::floatFromHalf(v);
    }
    case ElementType::F32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case ElementType::U32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
  return 0.0;
}

GoldenBuffer goldenBuffer(const std::string& name, const raster::ColorSurface& s,
                          const raster::PrecisionModel& model) {
  const raster::FormatInfo info = raster::formatInfo(s.format());
  return {name,
          info.name,
          s.width(),
          s.height(),
          info.channels,
          elementType(s.format()),
          raster::describe(model),
          {s.bytes().begin(), s.bytes().end()}};
}

std::vector<GoldenBuffer> goldenBuffers(const RenderResult& frame,
                                        const raster::PrecisionModel& model) {
  std::vector<GoldenBuffer> out{goldenBuffer("lit", *frame.lit, model)};
  for (size_t i = 0; i < frame.visibility.size(); ++i)
    out.push_back(goldenBuffer("V" + std::to_string(i), *frame.visibility[i], model));
  // A technique's per-sample direct light, where it wrote one (dcs08).
  for (size_t i = 0; i < frame.direct.size(); ++i)
    if (frame.direct[i])
      out.push_back(goldenBuffer("direct" + std::to_string(i), *frame.direct[i], model));
  return out;
}

std::string GoldenCheck::summary() const {
  std::string s;
  for (const std::string& m : messages)
    s += m + "\n";
  return s;
}

GoldenCheck checkGolden(const std::string& dir, const std::string& name,
                        const std::vector<GoldenBuffer>& buffers, const std::string& report_dir) {
  GoldenCheck result;
  auto problem = [&](GoldenCheck::Status status, const std::string& message) {
    if (result.status == GoldenCheck::Status::Match || status == GoldenCheck::Status::Corrupt) {
      result.status = status;
    }
    result.messages.push_back(message);
  };
  const std::string json_path = dir + "/" + name + ".json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(json_path, ec)) {
    problem(GoldenCheck::Status::Missing,
            name + ": no golden " + json_path +
                " (create it with `penumbra golden update DIR --only " + name +
                "` or PENUMBRA_UPDATE_GOLDENS=1)");
    return result;
  }
  nlohmann::json doc;
  try {
    std::ifstream in(json_path);
    doc = nlohmann::json::parse(in);
    (void)doc.at("buffers").size();
  } catch (const nlohmann::json::exception& e) {
    problem(GoldenCheck::Status::Corrupt,
            name + ": corrupt golden " + json_path + " (" + e.what() + ")");
    return result;
  }
  std::vector<std::string> seen;
  for (const GoldenBuffer& actual : buffers) {
    seen.push_back(actual.name);
    const nlohmann::json* entry = nullptr;
    for (const nlohmann::json& b : doc["buffers"])
      if (b.value("name", "") == actual.name) entry = &b;
    if (entry == nullptr) {
      problem(GoldenCheck::Status::Missing, name + "/" + actual.name + ": not in the golden");
      continue;
    }
    // The stored values first, on every check: a golden whose image was
    // edited without its hash (or the reverse) is corrupt even when the
    // frame matches the hash, so the picture a reviewer sees is the one the
    // hash approves.
    GoldenBuffer expected;
    if (!readStored(dir + "/" + name, *entry, expected)) {
      problem(GoldenCheck::Status::Corrupt,
              name + "/" + actual.name + ": corrupt golden: " + dir + "/" + name + "/" +
                  entry->value("file", dataFile(actual)) +
                  " is missing, unreadable or does not match the hash in " + json_path);
      continue;
    }
    const nlohmann::json want = header(actual);
    if (entry->value("hash", "") == want["hash"]) continue;
    // Layout next: a different format, size or model is reported as such.
    bool layout_differs = false;
    for (const char* key : {"format", "width", "height", "channels", "type", "model"}) {
      if (!entry->contains(key) || (*entry)[key] != want[key]) {
        layout_differs = true;
        problem(GoldenCheck::Status::Mismatch,
                name + "/" + actual.name + ": " + key + " is " + want[key].dump() +
                    ", the golden has " + (entry->contains(key) ? (*entry)[key].dump() : "none"));
      }
    }
    if (layout_differs) continue;
    problem(GoldenCheck::Status::Mismatch, describeDiff(name, expected, actual, report_dir));
  }
  for (const nlohmann::json& b : doc["buffers"]) {
    const std::string n = b.value("name", "");
    if (std::find(seen.begin(), seen.end(), n) == seen.end()) {
      problem(GoldenCheck::Status::Mismatch, name + "/" + n + ": in the golden but not produced");
    }
  }
  return result;
}

std::string writeGolden(const std::string& dir, const std::string& name,
                        const std::vector<GoldenBuffer>& buffers, const nlohmann::json& recipe) {
  std::filesystem::create_directories(dir + "/" + name);
  nlohmann::json old;
  {
    std::ifstream in(dir + "/" + name + ".json");
    if (in) old = nlohmann::json::parse(in, nullptr, false);
  }
  std::ostringstream changes;
  nlohmann::json doc = {{"name", name}, {"buffers", nlohmann::json::array()}};
  if (!recipe.is_null()) doc["recipe"] = recipe;
  std::vector<std::string> keep;
  for (const GoldenBuffer& b : buffers) {
    const nlohmann::json h = header(b);
    doc["buffers"].push_back(h);
    std::string before;
    if (old.is_object() && old.contains("buffers") && old["buffers"].is_array()) {
      for (const nlohmann::json& e : old["buffers"])
        if (e.is_object() && e.value("name", "") == b.name) before = e.value("hash", "");
    }
    if (before != h["hash"].get<std::string>()) {
      changes << name << "/" << b.name << ": " << (before.empty() ? "new" : before) << " -> "
              << h["hash"].get<std::string>() << "\n";
    }
    writeData(dir + "/" + name + "/" + dataFile(b), b);
    keep.push_back(dataFile(b));
    if (b.type != ElementType::U8) {
      writePng(dir + "/" + name + "/" + b.name + ".png", preview(b).image);
      keep.push_back(b.name + ".png");
    }
  }
  for (const auto& e : std::filesystem::directory_iterator(dir + "/" + name)) {
    if (std::find(keep.begin(), keep.end(), e.path().filename().string()) == keep.end()) {
      std::filesystem::remove(e.path());
    }
  }
  const std::string text = doc.dump(2) + "\n";
  writeFileAtomically(dir + "/" + name + ".json", std::span<const char>(text.data(), text.size()));
  return changes.str();
}

bool goldenUpdateAllowed(bool force) {
  const char* ci = std::getenv("CI");
  return force || ci == nullptr || std::string(ci) != "true";
}

}  // namespace pipeline
