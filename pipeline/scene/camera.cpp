#include "pipeline/scene/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <glm/geometric.hpp>

#include "pipeline/geometry/deterministic_math.hpp"

namespace pipeline {

Mat4 lookAt(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up) {
  const glm::dvec3 f = glm::normalize(target - eye);
  const glm::dvec3 s = glm::normalize(glm::cross(f, up));
  const glm::dvec3 u = glm::cross(s, f);
  return {s.x,
          u.x,
          -f.x,
          0,
          s.y,
          u.y,
          -f.y,
          0,
          s.z,
          u.z,
          -f.z,
          0,
          -glm::dot(s, eye),
          -glm::dot(u, eye),
          glm::dot(f, eye),
          1};
}

Mat4 perspective(double fovy_degrees, double aspect, double n, double f) {
  const double cot = 1.0 / deterministicTan(fovy_degrees * kPi / 360.0);
  Mat4 m{};
  m[0] = cot / aspect;
  m[5] = cot;
  m[10] = (f + n) / (n - f);
  m[11] = -1.0;
  m[14] = 2.0 * f * n / (n - f);
  return m;
}

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k)
        sum += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = sum;
    }
  }
  return r;
}

glm::dvec4 clipCoordinates(const Mat4& m, const glm::dvec4& p) {
  glm::dvec4 out;
  for (int row = 0; row < 4; ++row)
    out[row] = m[row] * p.x + m[4 + row] * p.y + m[8 + row] * p.z + m[12 + row] * p.w;
  return out;
}

glm::vec4 transformToClip(const Mat4& m, const glm::dvec4& p) {
  return glm::vec4(clipCoordinates(m, p));
}

glm::vec4 transformToClip(const Mat4& m, const glm::vec3& p) {
  return transformToClip(m, glm::dvec4(glm::dvec3(p), 1.0));  // m[12 + row] * 1 is exact
}

Mat4 inverse(const Mat4& m) {
  // Augmented [A | I] in row-major working storage.
  double a[4][8];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      a[r][c] = m[c * 4 + r];
      a[r][4 + c] = r == c ? 1.0 : 0.0;
    }
  }
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    if (a[pivot][col] == 0.0) throw std::invalid_argument("inverse: singular matrix");
    if (pivot != col)
      for (int c = 0; c < 8; ++c)
        std::swap(a[col][c], a[pivot][c]);
    const double inv = 1.0 / a[col][col];
    for (int c = 0; c < 8; ++c)
      a[col][c] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == col || a[r][col] == 0.0) continue;
      const double f = a[r][col];
      for (int c = 0; c < 8; ++c)
        a[r][c] -= f * a[col][c];
    }
  }
  Mat4 out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      out[c * 4 + r] = a[r][4 + c];
  return out;
}

glm::dvec3 unproject(const Mat4& inv, double x, double y, double depth, int width, int height) {
  const double ndc[4] = {2.0 * x / width - 1.0, 1.0 - 2.0 * y / height, 2.0 * depth - 1.0, 1.0};
  double out[4];
  for (int r = 0; r < 4; ++r)
    out[r] = inv[r] * ndc[0] + inv[4 + r] * ndc[1] + inv[8 + r] * ndc[2] + inv[12 + r] * ndc[3];
  return {out[0] / out[3], out[1] / out[3], out[2] / out[3]};
}

Mat4 viewProjection(const Camera& camera, int width, int height) {
  return multiply(perspective(camera.fov_y_degrees, static_cast<double>(width) / height,
                              camera.near, camera.far),
                  lookAt(camera.eye, camera.target, camera.up));
}

}  // namespace pipeline
