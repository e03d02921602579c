// The record of a frame's passes: each pass's name, wall time, draw count and
// summed DrawCounters (deterministic: they show what was skipped), and, with
// a dump folder, every buffer a pass names written after it as
// NN_pass_buffer.{png,exr} (8-bit targets and stencil as PNG, everything else
// as EXR, integer targets also as a packed-bits view of their top-left 16x16).
// Time is measured, never used for any result.
#pragma once

#include <chrono>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "raster/counters.hpp"
#include "raster/surface.hpp"

namespace pipeline {

struct PassRecord {
  std::string name;
  int light = -1;  // the light whose V the pass computes; -1: the frame's (prepass, shading)
  double seconds = 0.0;
  int draws = 0;
  raster::DrawCounters counters;
  // A technique's own deterministic counts (evaluations done and skipped...),
  // in the order first counted.
  std::vector<std::pair<std::string, uint64_t>> technique_counters;
  // A technique's choices in words (which layout it picked and why).
  std::vector<std::pair<std::string, std::string>> notes;
};

// A buffer a frame allocated, for the memory table of stats.json.
struct BufferInfo {
  std::string name, format;
  int width = 0, height = 0;
  size_t bytes = 0;
};

struct NamedBuffer {
  std::string name;
  const raster::ColorSurface* color = nullptr;
  const raster::DepthStencilSurface* depth_stencil = nullptr;  // writes depth and stencil
};

class PassLog {
 public:
  explicit PassLog(std::string dump_dir = "") : dump_dir_(std::move(dump_dir)) {}

  // Called with the pass name as each pass begins (progress, pixel traces).
  std::function<void(const std::string&)> on_begin;

  // The light the next passes compute V for (-1: none); with
  // `in_file_names` their dumps are named NN_lightL_PASS_BUFFER (scenes of
  // several lights, so two lights' passes of one name stay apart).
  void setLight(int light, bool in_file_names) {
    light_ = light;
    light_in_names_ = in_file_names;
  }
  int light() const { return light_; }
  void begin(const std::string& name);
  void add(const raster::DrawCounters& counters);       // one draw's (or a batch's) counters
  void count(const std::string& name, uint64_t value);  // adds to the open pass's counter
  void note(const std::string& name, const std::string& text);  // sets the open pass's note
  void end(const std::vector<NamedBuffer>& buffers = {});
  // Drops the open pass unrecorded (PassScope, on an exception).
  void abandon() noexcept { open_ = false; }

  // A technique's own surfaces (shadow maps, accumulation targets), counted
  // once per name in the frame's memory table.
  void noteBuffer(const BufferInfo& b);
  void noteBuffer(const std::string& name, const raster::ColorSurface& s);
  void noteBuffer(const std::string& name, const raster::DepthStencilSurface& s);
  const std::vector<BufferInfo>& buffers() const { return buffers_; }

  const std::vector<PassRecord>& passes() const { return passes_; }
  const std::string& current() const { return current_.name; }
  double totalSeconds() const;

 private:
  std::string dump_dir_;
  int light_ = -1;
  bool light_in_names_ = false;
  PassRecord current_;
  bool open_ = false;
  std::chrono::steady_clock::time_point start_;
  std::vector<PassRecord> passes_;
  std::vector<BufferInfo> buffers_;
};

// One pass of the log for the length of a scope, so begin and end cannot
// fall out of step: begun here; end(buffers) closes it with the buffers to
// dump; a scope left without end() closes it with none, or, when an
// exception is leaving it, drops the unfinished record.
class PassScope {
 public:
  PassScope(PassLog& log, const std::string& name)
      : log_(log), exceptions_(std::uncaught_exceptions()) {
    log_.begin(name);
  }
  ~PassScope() {
    if (ended_) return;
    if (std::uncaught_exceptions() > exceptions_) {
      log_.abandon();
      return;
    }
    try {
      log_.end();  // no buffers: writes nothing; only memory can run out
    } catch (...) {
      log_.abandon();
    }
  }
  PassScope(const PassScope&) = delete;
  PassScope& operator=(const PassScope&) = delete;
  void end(const std::vector<NamedBuffer>& buffers = {}) {
    ended_ = true;
    log_.end(buffers);
  }

 private:
  PassLog& log_;
  int exceptions_;
  bool ended_ = false;
};

}  // namespace pipeline
