#include "raster/pixel_trace.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace raster {

const char* fateName(FragmentFate f) {
  switch (f) {
    case FragmentFate::Scissor:
      return "scissor";
    case FragmentFate::HiZ:
      return "hi-z";
    case FragmentFate::DepthBounds:
      return "depth-bounds";
    case FragmentFate::EarlyStencil:
      return "early-stencil";
    case FragmentFate::EarlyDepth:
      return "early-depth";
    case FragmentFate::Discarded:
      return "discarded";
    case FragmentFate::LateStencil:
      return "late-stencil";
    case FragmentFate::LateDepth:
      return "late-depth";
    case FragmentFate::Written:
      return "written";
  }
  return "?";
}

namespace {

std::string vec(const glm::vec4& v, int channels) {
  std::string s = "(";
  char buf[32];
  for (int c = 0; c < channels; ++c) {
    std::snprintf(buf, sizeof buf, "%s%.9g", c ? ", " : "", static_cast<double>(v[c]));
    s += buf;
  }
  return s + ")";
}

std::string ivec(const glm::ivec4& v, int channels) {
  std::string s = "(";
  for (int c = 0; c < channels; ++c)
    s += (c ? ", " : "") + std::to_string(v[c]);
  return s + ")";
}

// A target's texel as the format stores it: 8-bit UNORM as its bytes (the
// carry-packed values a study reads), integers as integers, the rest as
// decoded values.
std::string texel(ColorFormat format, const glm::vec4& v) {
  const FormatInfo info = formatInfo(format);
  if (info.kind == ChannelKind::Unorm && info.bits == 8) {
    std::string s = "bytes (";
    for (int c = 0; c < info.channels; ++c)
      s += (c ? ", " : "") + std::to_string(static_cast<int>(std::lround(v[c] * 255.0f)));
    return s + ")";
  }
  return vec(v, info.channels);
}

// The program's output t: integer for an integer target (the value the
// program wrote, not the float view, which is 0 there), else its floats.
std::string output(const TracedFragment& f, int t) {
  for (const TracedTarget& target : f.targets) {
    if (target.index != t) continue;
    const ChannelKind kind = formatInfo(target.format).kind;
    if (kind == ChannelKind::Sint || kind == ChannelKind::Uint) return ivec(f.icolor[t], 4);
  }
  return vec(f.color[t], 4);
}

}  // namespace

std::string PixelTrace::table() const {
  std::ostringstream out;
  out << "pixel (" << x_ << ", " << y_ << "): " << fragments_.size() << " fragment"
      << (fragments_.size() == 1 ? "" : "s") << "\n";
  out << "  #  pass                      light  object        draw  prim  face   depth        fate"
         "           stencil   outputs / target before -> after\n";
  int n = 0;
  for (const TracedFragment& f : fragments_) {
    char head[768];
    // The pass and object names in full (a long one pushes the row right
    // rather than being cut); '-' for the frame's passes and merged draws.
    const std::string light = f.light < 0 ? "-" : std::to_string(f.light);
    std::snprintf(head, sizeof head, "%3d  %-24s %5s  %-12s %5d %5u  %-5s  %-11.9g  %-13s", n++,
                  f.pass.c_str(), light.c_str(), f.object.empty() ? "-" : f.object.c_str(), f.draw,
                  f.primitive, f.front_facing ? "front" : "back", static_cast<double>(f.z),
                  fateName(f.fate));
    out << head;
    if (f.has_depth_stencil) {
      char st[32];
      std::snprintf(st, sizeof st, "  %3u->%-3u", f.stencil_before, f.stencil_after);
      out << st;
    } else {
      out << "  -        ";
    }
    if (f.shaded) {
      for (int t = 0; t < f.outputs; ++t)
        out << "  out" << t << "=" << output(f, t);
    }
    for (const TracedTarget& t : f.targets) {
      const int ch = formatInfo(t.format).channels;
      out << "  target" << t.index << " " << formatInfo(t.format).name << " "
          << texel(t.format, t.before) << " -> " << texel(t.format, t.after);
      std::string flags;
      for (int c = 0; c < ch; ++c) {
        if (t.flags[c] == 's') flags += std::string(" ") + "rgba"[c] + " saturated";
        if (t.flags[c] == 'w') flags += std::string(" ") + "rgba"[c] + " wrapped";
        if (t.flags[c] == 'o') flags += std::string(" ") + "rgba"[c] + " overflowed";
      }
      if (!flags.empty()) out << " [" << flags.substr(1) << "]";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace raster
