// The per-edge term of the optimized soft shadow volume algorithm for a
// textured rect light (Assarsson et al. 2003, section 4.2; its 4D coverage
// table holds exactly these values): the light's emission in the region the
// untextured term measures by area (the minor sector between the rays from
// the centre through p0 and p1, beyond the segment), as a fraction of the
// whole light's emission.
// The emission is piecewise constant over a grid of cells on the unit square
// (the light in its own coordinates, [-1, 1]^2, y up): the emission image's
// texels, or a part of them for a split light. The region is a convex
// polygon, and by Green's theorem its integral is the boundary integral of
// F dy, F(x, y) = the emission from x = -1 to x along y's row. F is linear
// in x inside a cell, so each piece of a boundary segment between two grid
// lines adds (F(start) + F(end)) / 2 times its dy exactly: O(columns + rows)
// per segment, no sampling. Templated on the scalar like edge_coverage.hpp:
// float in the fragment program, double in the tables and tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/vec2.hpp>

#include "shaders_cpp/ssv03/edge_coverage.hpp"

namespace shaders {

template <class T>
struct EmissionGrid {
  int columns = 0, rows = 0;
  std::vector<T> xs, ys;   // cell boundaries, increasing from -1 to 1 (columns + 1, rows + 1)
  std::vector<T> density;  // row-major, row 0 at y = -1; integrates to 1 over the square
  std::vector<T> prefix;   // (columns + 1) per row: F at each x boundary of that row
  T cell(int i, int j) const { return density[static_cast<size_t>(j) * columns + i]; }
  T F(int i, int j, T x) const {  // inside column i of row j
    return prefix[static_cast<size_t>(j) * (columns + 1) + i] + cell(i, j) * (x - xs[i]);
  }
};

// The cell index along one axis that a segment starting at `a` and moving
// by `d` enters first: the one to the side it moves to when a lies on a
// boundary.
template <class T>
int startCell(const std::vector<T>& bounds, T a, T d) {
  const int cells = static_cast<int>(bounds.size()) - 1;
  const auto first = bounds.begin() + 1, last = bounds.end() - 1;
  const int k = static_cast<int>(
      (d >= T(0) ? std::upper_bound(first, last, a) : std::lower_bound(first, last, a)) - first);
  return std::clamp(k, 0, cells - 1);
}

// The integral of F dy along the segment a -> b.
template <class T>
T emissionLineIntegral(const EmissionGrid<T>& g, glm::vec<2, T> a, glm::vec<2, T> b) {
  const T dx = b.x - a.x, dy = b.y - a.y;
  if (dy == T(0)) return T(0);
  int i = startCell(g.xs, a.x, dx), j = startCell(g.ys, a.y, dy);
  T t = T(0), sum = T(0);
  const int steps = g.columns + g.rows + 2;  // each step crosses a line or ends
  for (int s = 0; s < steps && t < T(1); ++s) {
    T tx = T(2), ty = T(2);
    if (dx > T(0) && i + 1 < g.columns) tx = (g.xs[i + 1] - a.x) / dx;
    if (dx < T(0) && i > 0) tx = (g.xs[i] - a.x) / dx;
    if (dy > T(0) && j + 1 < g.rows) ty = (g.ys[j + 1] - a.y) / dy;
    if (dy < T(0) && j > 0) ty = (g.ys[j] - a.y) / dy;
    const T tn = std::clamp(std::min({tx, ty, T(1)}), t, T(1));
    const T f0 = g.F(i, j, a.x + t * dx), f1 = g.F(i, j, a.x + tn * dx);
    sum += (f0 + f1) * T(0.5) * ((tn - t) * dy);
    t = tn;
    if (tx <= tn) i = std::clamp(i + (dx > T(0) ? 1 : -1), 0, g.columns - 1);
    if (ty <= tn) j = std::clamp(j + (dy > T(0) ? 1 : -1), 0, g.rows - 1);
  }
  return sum;
}

// The emission in the minor sector between the rays through a and b beyond
// the segment a b, over the light's: the polygon a, exit(a), the corners
// inside the sector, exit(b), b, counter-clockwise.
template <class T>
T emissionBeyondSegment(const EmissionGrid<T>& g, glm::vec<2, T> a, glm::vec<2, T> b) {
  glm::vec<2, T> boundary[4];
  const int m = squareSectorBoundary(a, b, boundary);
  if (m == 0) return T(0);  // an end on the centre: radial
  glm::vec<2, T> poly[6];
  int n = 0;
  poly[n++] = a;
  for (int k = 0; k < m; ++k)
    poly[n++] = boundary[k];
  poly[n++] = b;
  T sum = T(0);
  for (int k = 0; k < n; ++k)
    sum += emissionLineIntegral(g, poly[k], poly[(k + 1) % n]);
  return std::clamp(sum, T(0), T(1));
}

template <class T>
T texturedSquareBeyondFraction(const EmissionGrid<T>& g, const ProjectedEdge<T>& e) {
  return e.visible ? emissionBeyondSegment(g, e.p0, e.p1) : T(0);
}

}  // namespace shaders
