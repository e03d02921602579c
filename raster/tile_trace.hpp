// Pixel history in the tile rasterizer, as a policy type: rasterize_tile.hpp
// calls the same hooks on every path, and NoTrace's are empty, so the untraced
// instantiations compile to the plain loop. BlockTrace follows the one traced
// pixel (pixel_trace.hpp) through a block that covers it: which test ended
// its fragment, its depth and stencil before and after, the program's
// outputs, and each written target before and after the merge.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

#include "raster/blend.hpp"
#include "raster/block_coverage.hpp"
#include "raster/draw_context.hpp"
#include "raster/fragment.hpp"
#include "raster/pixel_trace.hpp"
#include "raster/surface.hpp"
#include "raster/texel.hpp"

namespace raster::detail {

// Pixel history: target t at (x, y) after the merge, with the channels that
// saturated, wrapped or overflowed (the unrounded blend result outside the
// format's range), given its value before and the program's outputs.
inline TracedTarget traceTarget(const TargetContext& t, int index, int x, int y,
                                const glm::vec4& before, const int64_t (&before_int)[4],
                                const glm::vec4& src, const glm::ivec4& isrc) {
  TracedTarget out;
  out.index = index;
  out.format = t.surface->format();
  out.before = before;
  out.after = t.surface->texel(x, y);
  const FormatInfo info = formatInfo(out.format);
  const BlendState& b = t.blend;
  for (int c = 0; c < info.channels; ++c) {
    if (((t.write_mask >> c) & 1) == 0) {
      out.flags[c] = '-';
      continue;
    }
    const bool alpha = c == 3;
    const BlendOp op = alpha ? b.alpha_op : b.color_op;
    const BlendFactor sfac = alpha ? b.src_alpha : b.src_color;
    const BlendFactor dfac = alpha ? b.dst_alpha : b.dst_color;
    if (info.kind == ChannelKind::Sint || info.kind == ChannelKind::Uint) {
      const int64_t ideal = b.enable ? blendInteger(op, isrc[c], sfac == BlendFactor::One,
                                                    before_int[c], dfac == BlendFactor::One)
                                     : int64_t{isrc[c]};
      const int64_t lo = info.kind == ChannelKind::Sint ? -(int64_t{1} << (info.bits - 1)) : 0;
      const int64_t hi = info.kind == ChannelKind::Sint ? (int64_t{1} << (info.bits - 1)) - 1
                                                        : (int64_t{1} << info.bits) - 1;
      if (ideal < lo || ideal > hi) {
        out.flags[c] = t.model.integer_overflow == IntegerOverflow::Wrap ? 'w' : 's';
      }
      continue;
    }
    double ideal = src[c];
    if (b.enable && op != BlendOp::Min && op != BlendOp::Max) {
      const double s = double{src[c]} * blendFactor(sfac, c, src, before, t.constant);
      const double d = double{before[c]} * blendFactor(dfac, c, src, before, t.constant);
      ideal = op == BlendOp::Add ? s + d : op == BlendOp::Subtract ? s - d : d - s;
    }
    // Saturated when the clamp moved the value by more than half a code:
    // the decoded operands are floats, so a sum that lands exactly on 1
    // (240/255 + 15/255) can come out a rounding above it.
    const double half_code = 0.5 / static_cast<double>((uint64_t{1} << info.bits) - 1);
    if (info.kind == ChannelKind::Unorm && (ideal < -half_code || ideal > 1.0 + half_code))
      out.flags[c] = 's';
    if (info.kind == ChannelKind::Half && std::fabs(ideal) > 65504.0) out.flags[c] = 'o';
    if (info.kind == ChannelKind::Float && std::isinf(static_cast<float>(ideal)) &&
        !std::isinf(src[c]) && !std::isinf(before[c])) {
      out.flags[c] = 'o';
    }
  }
  return out;
}

// The untraced policy: every hook is a no-op the optimiser removes.
struct NoTrace {
  NoTrace(const DrawContext&, const SetupTriangle&, const BlockPart&) {}
  static constexpr bool active() { return false; }
  static constexpr bool is(int) { return false; }
  static constexpr bool pending() { return false; }
  void depthReady(const float*) {}
  void dropOutside(uint64_t, FragmentFate) {}
  void rejectBlock(FragmentFate) {}
  void start() {}
  void finish(FragmentFate) {}
  template <int T>
  void shaded(const FragmentOutput<T>&) {}
  void passed(float) {}
  template <class Merge>
  void mergeTraced(int, Merge&&) {}
};

// The traced policy, for the block that holds the traced pixel.
class BlockTrace {
 public:
  BlockTrace(const DrawContext& ctx, const SetupTriangle& tri, const BlockPart& b)
      : ctx_(ctx), tri_(tri), ox_(b.ox), oy_(b.oy) {
    const int tx = ctx.trace->x(), ty = ctx.trace->y();
    if ((tx >> kBlockShift) == b.bx && (ty >> kBlockShift) == b.by) {
      const int bit = (ty & 7) * 8 + (tx & 7);
      if ((b.mask >> bit) & 1) bit_ = bit;
    }
  }
  // The block covers the traced pixel (and the scissor kept it): the fast
  // paths step aside for the per-sample one.
  bool active() const { return bit_ >= 0; }
  bool is(int bit) const { return bit == bit_; }
  // A fragment of the traced pixel is open (shaded and passed, or started).
  bool pending() const { return bit_ >= 0 && fragment_.has_value(); }
  // The block's interpolated depths: fragments started from now on carry z
  // (those ended by a whole-block test before it carry 0).
  void depthReady(const float* zs) {
    if (bit_ >= 0) z_ = zs[bit_];
  }

  // The scissor keeps only `keep`: a traced pixel outside it ends there.
  void dropOutside(uint64_t keep, FragmentFate fate) {
    if (bit_ >= 0 && ((keep >> bit_) & 1) == 0) {
      start();
      finish(fate);
      bit_ = -1;
    }
  }
  // The whole block was rejected by `fate`'s test.
  void rejectBlock(FragmentFate fate) {
    if (bit_ >= 0) {
      start();
      finish(fate);
    }
  }

  void start() {
    fragment_.emplace();
    TracedFragment& f = *fragment_;
    f.pass = ctx_.trace->pass();
    f.light = ctx_.trace->light();
    f.draw = ctx_.draw_index;
    f.object = ctx_.trace->objectOf(f.draw);
    f.primitive = tri_.primitive;
    f.front_facing = tri_.front_facing;
    f.z = z_;
    if (DepthStencilSurface* ds = ctx_.depth_stencil; ds != nullptr) {
      f.has_depth_stencil = true;
      f.depth_before = f.depth_after = ds->depthRow(py())[px()];
      f.stencil_before = f.stencil_after = ds->stencilRow(py())[px()];
    }
  }
  void finish(FragmentFate fate) {
    fragment_->fate = fate;
    if (DepthStencilSurface* ds = ctx_.depth_stencil; ds != nullptr) {
      fragment_->depth_after = ds->depthRow(py())[px()];
      fragment_->stencil_after = ds->stencilRow(py())[px()];
    }
    ctx_.trace->record(std::move(*fragment_));
    fragment_.reset();
  }
  template <int T>
  void shaded(const FragmentOutput<T>& out) {
    fragment_->shaded = true;
    fragment_->outputs = T;
    for (int t = 0; t < T; ++t) {
      fragment_->color[t] = out.color[t];
      fragment_->icolor[t] = out.icolor[t];
    }
  }
  // Every test passed at depth z; the merge (or, without targets, now) ends it.
  void passed(float z) { fragment_->z = z; }

  // The block's merge with the traced fragment's targets read before and
  // after it.
  template <class Merge>
  void mergeTraced(int targets, Merge&& merge) {
    glm::vec4 before[kMaxColorTargets]{};
    int64_t before_int[kMaxColorTargets][4] = {};
    for (int t = 0; t < targets; ++t) {
      const ColorSurface* s = ctx_.target[t].surface;
      if (s == nullptr) continue;
      before[t] = s->texel(px(), py());
      if (isIntegerFormat(s->format())) {
        const uint8_t* p = s->row(py()) + px() * formatInfo(s->format()).bytes_per_pixel;
        for (int c = 0; c < formatInfo(s->format()).channels; ++c)
          before_int[t][c] = decodeInteger(s->format(), p, c);
      }
    }
    merge();
    for (int t = 0; t < targets; ++t) {
      if (ctx_.target[t].surface == nullptr) continue;
      fragment_->targets.push_back(traceTarget(ctx_.target[t], t, px(), py(), before[t],
                                               before_int[t], fragment_->color[t],
                                               fragment_->icolor[t]));
    }
    finish(FragmentFate::Written);
  }

 private:
  int px() const { return ox_ + (bit_ & 7); }
  int py() const { return oy_ + (bit_ >> 3); }

  const DrawContext& ctx_;
  const SetupTriangle& tri_;
  int ox_, oy_;
  int bit_ = -1;
  float z_ = 0.0f;  // the traced sample's depth once interpolated
  std::optional<TracedFragment> fragment_;
};

}  // namespace raster::detail
