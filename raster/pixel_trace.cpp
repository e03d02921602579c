#include "raster/pixel_trace.hpp"

#include <cstdio>
#include <sstream>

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

}  // namespace

std::string PixelTrace::table() const {
  std::ostringstream out;
  out << "pixel (" << x_ << ", " << y_ << "): " << fragments_.size() << " fragment"
      << (fragments_.size() == 1 ? "" : "s") << "\n";
  out << "  #  pass                      draw  prim  face   depth        fate           "
         "stencil   outputs / target before -> after\n";
  int n = 0;
  for (const TracedFragment& f : fragments_) {
    char head[160];
    std::snprintf(head, sizeof head, "%3d  %-24.24s %5d %5u  %-5s  %-11.9g  %-13s", n++,
                  f.pass.c_str(), f.draw, f.primitive, f.front_facing ? "front" : "back",
                  static_cast<double>(f.z), fateName(f.fate));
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
        out << "  out" << t << "=" << vec(f.color[t], 4);
    }
    for (const TracedTarget& t : f.targets) {
      const int ch = formatInfo(t.format).channels;
      out << "  target" << t.index << " " << formatInfo(t.format).name << " " << vec(t.before, ch)
          << " -> " << vec(t.after, ch);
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
