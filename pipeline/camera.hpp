// The camera transform, on the CPU in double (gluLookAt and gluPerspective
// semantics, the tangent from deterministic_math.hpp): world positions go to
// clip space in double and are rounded once to float, so raster and any peer
// renderer are fed identical clip-space vertices.
#pragma once

#include <array>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/scene.hpp"

namespace pipeline {

using Mat4 = std::array<double, 16>;  // column-major

Mat4 lookAt(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up);
Mat4 perspective(double fovy_degrees, double aspect, double near, double far);
Mat4 multiply(const Mat4& a, const Mat4& b);
glm::vec4 transformToClip(const Mat4& m, const glm::vec3& p);

// perspective(fov, width / height, near, far) * lookAt(eye, target, up).
Mat4 viewProjection(const Camera& camera, int width, int height);

}  // namespace pipeline
