// The stability curves: where float32 breaks. The stress suite's control
// scene (`plate`) scaled from 1e-3 to 1e6 and moved from 0 to 1e7 away from
// the origin (transformedScene: camera, lights and the shadow maps' near
// plane with it), everything else fixed, rendered by every configuration.
// The true V does not change under either transform, so every point is
// judged against the reference of the untransformed scene, and the Embree
// reference of each transformed scene is one more row ("reference"): the
// ray tracer's own float32 limit. Writes curves.csv, curves.json and
// curves.md (a table per axis, and the first point at which each
// configuration leaves its noise floor).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pipeline/stress/stress_run.hpp"

namespace pipeline {

struct CurvePoint {
  std::string axis;  // "scale" or "offset"
  double value = 0.0;
  std::string config;  // a StressConfig label, or "reference"
  bool finished = false;
  std::string failure;
  uint64_t not_finite = 0;
  ErrorStats receivers, penumbra;  // against the untransformed scene's reference
  double seconds = 0.0;
};

struct CurveOptions {
  int size = 64;
  int samples = 256;
  int threads = 0;
  bool quick = false;  // three points an axis
  std::string cache_dir;
  std::function<void(const std::string&)> progress;
};

std::vector<double> curveScales(bool quick);   // 1e-3 ... 1e6 by decades
std::vector<double> curveOffsets(bool quick);  // 0, 1e1 ... 1e7 by decades
// The offset's direction: (0.6, 0.8, 0), so |offset| is the distance.
inline constexpr double kCurveOffsetX = 0.6, kCurveOffsetY = 0.8;

std::vector<CurvePoint> stabilityCurves(const std::vector<StressConfig>& configs,
                                        const CurveOptions& options);

// Walking `axis` from its base (scale 1, offset 0) upward (or, with
// upward false, downward), the first value at which the configuration's
// receivers RMSE exceeds max(2 e, e + 0.01), e its error at the base, or at
// which it did not finish or V was not finite; NaN when none does.
double leavesFloorAt(const std::vector<CurvePoint>& points, const std::string& config,
                     const std::string& axis, bool upward);

void writeCurves(const std::string& out_dir, const std::string& command,
                 const std::vector<CurvePoint>& points, const CurveOptions& options);

}  // namespace pipeline
