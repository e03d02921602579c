#include "pipeline/frame/pass_log.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"

namespace pipeline {
namespace {

// "shadow volumes (z-pass)" -> "shadow_volumes_z_pass": runs of anything
// but letters and digits become one '_', none at the ends.
std::string slug(const std::string& s) {
  std::string out;
  bool gap = false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) {
      gap = true;
      continue;
    }
    if (gap && !out.empty()) out += '_';
    gap = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

}  // namespace

void PassLog::begin(const std::string& name) {
  if (open_) throw std::logic_error("PassLog: pass '" + current_.name + "' is still open");
  current_ = PassRecord{name, light_, 0.0, 0, {}, {}, {}};
  open_ = true;
  if (on_begin) on_begin(name);
  start_ = std::chrono::steady_clock::now();
}

void PassLog::add(const raster::DrawCounters& counters) {
  current_.counters += counters;
  ++current_.draws;
}

void PassLog::count(const std::string& name, uint64_t value) {
  for (auto& [n, v] : current_.technique_counters) {
    if (n == name) {
      v += value;
      return;
    }
  }
  current_.technique_counters.emplace_back(name, value);
}

void PassLog::note(const std::string& name, const std::string& text) {
  for (auto& [n, t] : current_.notes) {
    if (n == name) {
      t = text;
      return;
    }
  }
  current_.notes.emplace_back(name, text);
}

void PassLog::end(const std::vector<NamedBuffer>& buffers) {
  if (!open_) throw std::logic_error("PassLog: end() without begin()");
  current_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  open_ = false;
  passes_.push_back(current_);
  if (dump_dir_.empty() || buffers.empty()) return;
  std::filesystem::create_directories(dump_dir_);
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%02zu_", passes_.size());
  const std::string light = light_in_names_ && current_.light >= 0
                                ? "light" + std::to_string(current_.light) + "_"
                                : std::string();
  const std::string base = dump_dir_ + "/" + prefix + light + slug(current_.name) + "_";
  for (const NamedBuffer& b : buffers) {
    const std::string name = base + slug(b.name);
    if (b.color != nullptr) {
      if (isEightBit(b.color->format())) {
        writePng(name + ".png", surfaceBytes(*b.color));
      } else {
        writeExr(name + ".exr", surfaceValues(*b.color));
      }
      if (raster::isIntegerFormat(b.color->format())) {
        writePng(name + ".bits.png", packedBitsView(*b.color, 0, 0, 16, 16));
      }
    }
    if (b.depth_stencil != nullptr) {
      writeExr(name + "_depth.exr", depthValues(*b.depth_stencil));
      writePng(name + "_stencil.png", stencilBytes(*b.depth_stencil));
    }
  }
}

void PassLog::noteBuffer(const BufferInfo& b) {
  for (const BufferInfo& e : buffers_)
    if (e.name == b.name) return;
  buffers_.push_back(b);
}

void PassLog::noteBuffer(const std::string& name, const raster::ColorSurface& s) {
  noteBuffer({name, raster::formatInfo(s.format()).name, s.width(), s.height(), s.bytes().size()});
}

void PassLog::noteBuffer(const std::string& name, const raster::DepthStencilSurface& s) {
  noteBuffer({name,
              s.format() == raster::DepthFormat::D24_UNORM_S8_UINT ? "D24_UNORM_S8_UINT"
                                                                   : "D32_FLOAT_S8_UINT",
              s.width(), s.height(), static_cast<size_t>(s.width()) * s.height() * 5});
}

double PassLog::totalSeconds() const {
  double t = 0.0;
  for (const PassRecord& p : passes_)
    t += p.seconds;
  return t;
}

}  // namespace pipeline
