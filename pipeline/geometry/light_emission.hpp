// A rect light's emission image as the weights of its area: what the
// reference, accum and ssv03 integrate the light's visibility against.
// The image is piecewise constant (nearest texels) over the light in its
// own coordinates (s, t) in [-1, 1]^2, the point centre + s half_u + t
// half_v: column 0 at s = -1, the image's top row at t = +1. A texel's
// weight is the Rec. 709 luminance of its stored values (no colour-space
// conversion): the light stays one colour (`color` x `intensity`), the image
// says how that power is spread over the rectangle, so a uniform image is
// the same light as none. With `"emission_channels": "rgb"` the loader
// turns the light into three, one per channel (colour that channel of
// `color` x the image's mean in it over its mean luminance), each weighed by
// its channel: V per channel, the paper's 3 MB table as three 1 MB ones.
// An animated light (a sequence) uses the scene's frame (Light::frame).
// Everything is in double; the fragment program gets a float copy.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

#include "pipeline/scene/scene.hpp"
#include "shaders_cpp/ssv03/textured_coverage.hpp"

namespace pipeline {

bool hasEmission(const Light& light);

// The luminance weight of a texel (stored values; finite, >= 0 as the
// scene loader checks), and the weight the light uses: the luminance or its
// emission_channel's value.
double emissionLuminance(const ImageRGBA& image, int x, int y);
double emissionWeight(const Light& light, const ImageRGBA& image, int x, int y);

// The grid of the light's frame, its density integrating to 1 over the square.
// InputError when every texel is black (the light emits nothing).
shaders::EmissionGrid<double> emissionGrid(const Light& light);

// The density at (s, t), for the sample-based techniques; texel edges
// belong to the texel on their right / above (the last one holds s = 1).
double emissionDensity(const shaders::EmissionGrid<double>& grid, const glm::dvec2& st);

// The weights of unit samples u on the light (the density at 2u - 1),
// normalised to sum to 1: what the reference and accum weigh their samples
// by. Empty without an emission; InputError when no sample lies on an
// emitting texel (too few samples for the image).
std::vector<double> emissionSampleWeights(const Light& light, const std::vector<glm::dvec2>& unit);

// The part of the grid over [s0, s1] x [t0, t1] as a grid of its own (the
// square mapped to that rectangle), and that part's share of the light's
// emission. A part that emits nothing comes back with share 0 and a uniform
// density (never used).
shaders::EmissionGrid<double> emissionSubGrid(const shaders::EmissionGrid<double>& grid, double s0,
                                              double s1, double t0, double t1, double& share);

shaders::EmissionGrid<float> toFloat(const shaders::EmissionGrid<double>& grid);

}  // namespace pipeline
