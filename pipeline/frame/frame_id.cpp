#include "pipeline/frame/frame_id.hpp"

#include <cstdio>

#include "pipeline/golden/fnv1a.hpp"
#include "pipeline/scene/camera.hpp"

namespace pipeline {

std::string frameId(const Scene& scene, int light, int width, int height) {
  Fnv1a key;
  key.value(width);
  key.value(height);
  key.value(viewProjection(scene.camera, width, height));
  const Light& l = scene.lights.at(static_cast<size_t>(light));
  key.value(light);
  key.value(l.type);
  key.value(l.center);
  key.value(l.radius);
  key.value(l.half_u);
  key.value(l.half_v);
  key.value(l.emission_channel);
  if (!l.emission.empty()) {
    const ImageRGBA& e = l.emissionImage();
    key.add(e.rgba.data(), e.rgba.size() * sizeof(float));
  }
  for (const SceneObject& o : scene.objects) {
    key.value(o.casts);
    key.value(o.receives);
    key.value(o.opacity);
    key.add(o.mesh.positions.data(), o.mesh.positions.size() * sizeof(glm::vec3));
    key.add(o.mesh.triangles.data(), o.mesh.triangles.size() * sizeof(o.mesh.triangles[0]));
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(key.h));
  return hex;
}

}  // namespace pipeline
