// Convex solids (wedge halves) drawn so that only the receivers inside
// them run the program: ssv03's two-pass stencil culling (its front faces
// in front of the receiver mark stencil 1, its back faces behind it shade
// where the mark is and clear it), the solids that hold the eye shaded from
// their back faces alone, or, culling off, their front faces with the
// program testing the solid's planes. Used by ssv03 and dcs08.
#pragma once

#include <span>

#include "pipeline/passes/pass_states.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {

struct CulledSolidStates {
  raster::PipelineState mark, shade, shade_eye_inside, unculled;
};

// The four states, `writes` adjusting the shading ones to the technique's
// targets (colour masks, blending).
template <class Writes>
CulledSolidStates culledSolidStates(const Writes& writes) {
  CulledSolidStates s;
  s.mark = stencilMarkPass();
  s.shade = writes(stencilMarkedShadePass());
  s.shade_eye_inside = s.shade;  // no front faces to mark
  s.shade_eye_inside.depth_stencil.stencil_test = false;
  s.unculled = writes(additiveFacesPass(raster::CompareFunc::Less, raster::CullMode::Back));
  return s;
}

// One solid's triangles into the open batch; `marks` holds the depth-stencil
// the marks go to, `target` the program's colour targets.
template <class FS>
void drawCulledSolid(raster::Device& device, const raster::Framebuffer& marks,
                     const raster::Framebuffer& target, const CulledSolidStates& states,
                     bool culling, bool eye_inside, std::span<const glm::vec4> tris, const FS& fs) {
  if (!culling) {
    device.draw(target, states.unculled, tris, shaders::ClipPositionVertex{}, fs);
  } else if (eye_inside) {
    device.draw(target, states.shade_eye_inside, tris, shaders::ClipPositionVertex{}, fs);
  } else {
    device.draw(marks, states.mark, tris, shaders::ClipPositionVertex{}, raster::NullFragment{});
    device.draw(target, states.shade, tris, shaders::ClipPositionVertex{}, fs);
  }
}

}  // namespace pipeline
