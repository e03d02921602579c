// Error metrics of a technique against the reference (reference.hpp).
// On V: RMSE, mean absolute error, max absolute error, the 99th percentile of
// |error| (nearest rank: the ceil(0.99 n)-th smallest), the share of
// pixels with |error| > 1/255 and > 1/32, and the count that differ at all; each over all receiver
// pixels and over the penumbra (receiver pixels whose reference V is strictly between 0 and 1). On
// the lit image: RMSE in 8-bit units by OpenImageIO's ImageBufAlgo::compare. Sums in double, in
// pixel order.
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/reference.hpp"

namespace pipeline {

struct ErrorStats {
  size_t pixels = 0;
  size_t differing = 0;  // |error| > 0
  double rmse = 0, mae = 0, max_abs = 0, p99 = 0, over_1_255 = 0, over_1_32 = 0;
  nlohmann::json json() const;
};

struct VisibilityMetrics {
  ErrorStats receivers, penumbra;
  nlohmann::json json() const;
};

// v: the technique's V, row 0 at the top, the reference's size; pixels where
// mask is 0 are not counted.
VisibilityMetrics compareVisibility(const std::vector<float>& v, const std::vector<float>& ref,
                                    const std::vector<uint8_t>& mask);
// The error against `against` over the penumbra of `penumbra_of` (the
// reference): a technique against its exact twin on the true penumbra.
VisibilityMetrics compareVisibility(const std::vector<float>& v, const std::vector<float>& against,
                                    const std::vector<uint8_t>& mask,
                                    const std::vector<float>& penumbra_of);

// RMSE of two 8-bit images of one size and channel count, in 8-bit units.
double rmse8(const Image8& a, const Image8& b);

}  // namespace pipeline
