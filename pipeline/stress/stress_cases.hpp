// The stress suite's adversarial scenes: each a named case built in memory
// (procedural meshes, or the shipped teapot) to break shadow algorithms in
// one way, with its intent written down: which configuration it provokes
// and which technique's known artifact it is expected to show. A case's
// geometry is fixed bits: every machine builds the same floats.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct StressCase {
  std::string name;
  std::string intent;  // what it is built to break, and what is expected to go wrong
  bool quick = false;  // in `penumbra stress --quick`
  Scene scene;
};

struct StressCaseInfo {
  std::string name, intent;
  bool quick = false;
};

// Every case, in the report's order, without building the scenes.
std::vector<StressCaseInfo> stressCaseList();
// One case by name (InputError for an unknown name, naming the nearest).
StressCase makeStressCase(const std::string& name);

// The pieces the cases are built of (and the property tests' random scenes):
// the mesh mapped p -> p * scale + offset in double, rounded once to float;
// a one-sided square in the plane y facing +y; an object with its topology;
// a sphere light; and the frame every case starts from (a 6 x 6 ground
// that receives and casts nothing, the camera above and in front, 128 x 128).
TriangleMesh placedMesh(TriangleMesh mesh, const glm::dvec3& scale, const glm::dvec3& offset);
TriangleMesh stressSquare(double x0, double z0, double x1, double z1, double y);
void addStressObject(Scene& scene, const std::string& name, TriangleMesh mesh, bool casts,
                     bool receives);
Light stressSphereLight(const glm::dvec3& center, double radius);
Scene stressGround(const std::string& name, const Light& light);

// The scene with every coordinate mapped p -> p * scale + offset in double
// (meshes rounded once to float), the camera's planes and the lights'
// sizes scaled, and every technique's world-unit parameter (the shadow
// maps' `near`) scaled with it: the stability curves' transform, which
// changes nothing but the numbers' magnitude.
Scene transformedScene(const Scene& scene, double scale, const glm::dvec3& offset);

}  // namespace pipeline
