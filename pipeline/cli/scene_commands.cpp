// penumbra list (techniques and their parameters) and penumbra info SCENE
// (what a scene contains: triangles, casters, lights, open and non-manifold
// edges — what the shadow-volume techniques need to know).
#include <cstdio>

#include "pipeline/cli/commands.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/scene/scene.hpp"

namespace cli {

int runList() {
  for (const auto& t : pipeline::techniques()) {
    const pipeline::TechniqueInfo& info = t->info();
    std::printf("%-10s %s [%s]\n", info.id.c_str(), info.title.c_str(), info.reference.c_str());
    for (const pipeline::ParamSpec& p : info.params)
      std::printf("    %s\n", p.describe().c_str());
  }
  return 0;
}

int runInfo(const std::string& path, std::optional<int> frame) {
  const pipeline::Scene s = pipeline::loadScene(path, frame);
  std::printf("scene %s: %s\n", s.name.c_str(), s.description.c_str());
  std::printf("  resolution %dx%d; camera eye (%g, %g, %g) target (%g, %g, %g) fov %g\n", s.width,
              s.height, s.camera.eye.x, s.camera.eye.y, s.camera.eye.z, s.camera.target.x,
              s.camera.target.y, s.camera.target.z, s.camera.fov_y_degrees);
  for (size_t i = 0; i < s.lights.size(); ++i) {
    const pipeline::Light& l = s.lights[i];
    if (l.type == pipeline::LightType::Sphere) {
      std::printf("  light %zu: sphere at (%g, %g, %g), radius %g%s\n", i, l.center.x, l.center.y,
                  l.center.z, l.radius, l.isPoint() ? " (a point light)" : "");
    } else if (l.type == pipeline::LightType::Disk) {
      const glm::dvec3 n = l.isPoint() ? glm::dvec3(0.0) : l.normal();
      std::printf("  light %zu: disk at (%g, %g, %g), normal (%g, %g, %g), radius %g%s\n", i,
                  l.center.x, l.center.y, l.center.z, n.x, n.y, n.z, l.radius,
                  l.isPoint() ? " (a point light)" : "");
    } else {
      std::printf("  light %zu: rect at (%g, %g, %g), half-edges (%g, %g, %g) (%g, %g, %g)%s\n", i,
                  l.center.x, l.center.y, l.center.z, l.half_u.x, l.half_u.y, l.half_u.z,
                  l.half_v.x, l.half_v.y, l.half_v.z, l.isPoint() ? " (a point light)" : "");
    }
    if (!l.emission.empty()) {
      std::printf(
          "    emission: %zu texture(s), frame %d in use, weighed by %s; colour (%g, %g, %g)\n",
          l.emission.size(), l.frame,
          l.emission_channel < 0    ? "luminance"
          : l.emission_channel == 0 ? "red"
          : l.emission_channel == 1 ? "green"
                                    : "blue",
          l.color.r, l.color.g, l.color.b);
    }
  }
  size_t casters = 0;
  for (const pipeline::SceneObject& o : s.objects) {
    casters += o.casts;
    const pipeline::MeshTopology& t = o.topology;
    std::printf(
        "  %-12s %7zu triangles %7zu vertices  %s%s  %s; %zu boundary, %zu non-manifold, %zu "
        "inconsistent edges, %zu degenerate triangles%s\n",
        o.name.c_str(), o.mesh.triangles.size(), t.vertices, o.casts ? "casts" : "     ",
        o.receives ? " receives" : "         ", t.closed() ? "closed" : "open", t.boundary_edges,
        t.nonmanifold_edges, t.inconsistent_edges, t.degenerate_triangles,
        o.opacity < 1.0 ? (", opacity " + std::to_string(o.opacity)).c_str() : "");
  }
  std::printf("  total: %zu triangles, %zu objects, %zu casters, %zu lights\n", s.triangleCount(),
              s.objects.size(), casters, s.lights.size());
  return 0;
}

}  // namespace cli
