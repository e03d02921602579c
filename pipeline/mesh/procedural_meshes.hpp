// The procedural meshes of the shipped scenes, built from + - * / sqrt and
// deterministic_math.hpp only, so every machine builds the same floats. All
// closed meshes are consistently wound counter-clockwise seen from outside.
#pragma once

#include <cstdint>

#include "pipeline/mesh/mesh.hpp"

namespace pipeline {

// Capped cylinder around +y: radius r, y in [0, height], `segments` sides.
TriangleMesh makeCylinder(double radius, double height, int segments);
// Icosphere of radius 1 at the origin, each face split 4^subdivisions times.
TriangleMesh makeIcosphere(int subdivisions);
// Axis-aligned box [-sx, sx] x [-sy, sy] x [-sz, sz] (a thin plate when sy is small).
TriangleMesh makeBox(double sx, double sy, double sz);
// Torus around +y: ring radius R, tube radius r.
TriangleMesh makeTorus(double ring_radius, double tube_radius, int ring_segments,
                       int tube_segments);
// A thin triangular prism in the xz plane with an acute apex at the origin:
// apex angle `degrees`, length along +x, thickness along y.
TriangleMesh makeAcutePrism(double degrees, double length, double thickness);
// Fractal terrain over [-size/2, size/2]^2 at y ~ 0: (cells+1)^2 vertices,
// 2 cells^2 triangles, heights a sum of `octaves` of value noise from `seed`.
TriangleMesh makeTerrain(int cells, double size, double amplitude, int octaves, uint64_t seed);
// Vertices with identical positions merged and renumbered in order of first
// use by the triangles (unused vertices dropped); triangle order kept.
TriangleMesh weldExact(const TriangleMesh& mesh);

}  // namespace pipeline
