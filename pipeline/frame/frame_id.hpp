// Which frame a visibility buffer belongs to: a hash of everything that fixes
// V (the camera's view-projection at the image size, the light, each
// object's flags, opacity and geometry), written into every V.exr and
// V_reference.exr, so that `compare` can refuse two images of different
// scenes, cameras, lights or sizes instead of reporting a meaningless error.
// The technique and its parameters are not part of it: comparing two
// techniques' V of one frame is the point.
#pragma once

#include <string>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

// The EXR attribute that carries it.
inline constexpr const char* kFrameAttribute = "penumbra:frame";

// 16 hex digits (FNV-1a 64 of the inputs above).
std::string frameId(const Scene& scene, int light, int width, int height);

}  // namespace pipeline
