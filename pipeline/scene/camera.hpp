// The camera transform, on the CPU in double (gluLookAt and gluPerspective
// semantics, the tangent from deterministic_math.hpp): world positions go to
// clip space in double and are rounded once to float, so raster and any peer
// renderer are fed identical clip-space vertices.
#pragma once

#include <array>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

using Mat4 = std::array<double, 16>;  // column-major

Mat4 lookAt(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up);
Mat4 perspective(double fovy_degrees, double aspect, double near, double far);
Mat4 multiply(const Mat4& a, const Mat4& b);
// m p in double, for homogeneous p (w = 0: a point at infinity) ...
glm::dvec4 clipCoordinates(const Mat4& m, const glm::dvec4& p);
// ... rounded to float; a vec3 is the point (p, 1), the same bits.
glm::vec4 transformToClip(const Mat4& m, const glm::dvec4& p);
glm::vec4 transformToClip(const Mat4& m, const glm::vec3& p);

// The inverse by Gauss-Jordan elimination with partial pivoting, in double
// (the same operations on every machine); throws std::invalid_argument when
// the matrix is singular.
Mat4 inverse(const Mat4& m);

// World position of window point (x, y) (top-left origin, pixels) at window
// depth d in [0, 1] (GL depth range), through inverse(view_projection).
glm::dvec3 unproject(const Mat4& inverse_vp, double x, double y, double depth, int width,
                     int height);

// perspective(fov, width / height, near, far) * lookAt(eye, target, up).
Mat4 viewProjection(const Camera& camera, int width, int height);

}  // namespace pipeline
