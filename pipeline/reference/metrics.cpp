#include "pipeline/reference/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "pipeline/io/buffer_images.hpp"

namespace pipeline {
namespace {

ErrorStats stats(std::vector<double> errors) {
  ErrorStats s;
  s.pixels = errors.size();
  if (errors.empty()) return s;
  double sum = 0, sum2 = 0;
  size_t over255 = 0, over32 = 0;
  for (double e : errors) {
    const double a = std::fabs(e);
    sum += a;
    sum2 += e * e;
    s.max_abs = std::max(s.max_abs, a);
    over255 += a > 1.0 / 255.0;
    over32 += a > 1.0 / 32.0;
    s.differing += a > 0.0;
  }
  const double n = static_cast<double>(errors.size());
  s.mae = sum / n;
  s.rmse = std::sqrt(sum2 / n);
  s.over_1_255 = static_cast<double>(over255) / n;
  s.over_1_32 = static_cast<double>(over32) / n;
  for (double& e : errors)
    e = std::fabs(e);
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * n));  // 1-based
  std::nth_element(errors.begin(), errors.begin() + (rank - 1), errors.end());
  s.p99 = errors[rank - 1];
  return s;
}

}  // namespace

nlohmann::json ErrorStats::json() const {
  return {{"pixels", pixels},
          {"differing", differing},
          {"rmse", rmse},
          {"mae", mae},
          {"max_abs", max_abs},
          {"p99", p99},
          {"share_over_1_255", over_1_255},
          {"share_over_1_32", over_1_32}};
}

nlohmann::json VisibilityMetrics::json() const {
  return {{"receivers", receivers.json()}, {"penumbra", penumbra.json()}};
}

VisibilityMetrics compareVisibility(const std::vector<float>& v, const std::vector<float>& ref,
                                    const std::vector<uint8_t>& mask) {
  return compareVisibility(v, ref, mask, ref);
}

VisibilityMetrics compareVisibility(const std::vector<float>& v, const std::vector<float>& against,
                                    const std::vector<uint8_t>& mask,
                                    const std::vector<float>& penumbra_of) {
  if (v.size() != against.size() || mask.size() != against.size() ||
      penumbra_of.size() != against.size()) {
    throw std::invalid_argument("compareVisibility: buffers of different sizes");
  }
  std::vector<double> all, pen;
  for (size_t i = 0; i < v.size(); ++i) {
    if (mask[i] == 0) continue;
    const double e = static_cast<double>(v[i]) - static_cast<double>(against[i]);
    all.push_back(e);
    if (penumbra_of[i] > 0.0f && penumbra_of[i] < 1.0f) pen.push_back(e);
  }
  return {stats(std::move(all)), stats(std::move(pen))};
}

double rmse8(const Image8& a, const Image8& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    throw std::invalid_argument("rmse8: images of different sizes");
  }
  const OIIO::ImageSpec spec(a.width, a.height, a.channels, OIIO::TypeDesc::UINT8);
  const OIIO::ImageBuf A(spec, const_cast<uint8_t*>(a.pixels.data()));
  const OIIO::ImageBuf B(spec, const_cast<uint8_t*>(b.pixels.data()));
  const OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(A, B, 0.0f, 0.0f);
  return r.rms_error * 255.0;
}

}  // namespace pipeline
