// penumbra list (techniques and their parameters) and penumbra info SCENE
// (what a scene contains: triangles, casters, lights, open and non-manifold
// edges — what the shadow-volume techniques need to know); with --json, the
// same as JSON for a machine, carrying the version and commit.
#include <cstdio>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "pipeline/cli/commands.hpp"
#include "pipeline/frame/build_info.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/scene/scene.hpp"

namespace cli {

namespace {

const char* typeName(pipeline::ParamSpec::Type t) {
  switch (t) {
    case pipeline::ParamSpec::Type::Int:
      return "int";
    case pipeline::ParamSpec::Type::Float:
      return "float";
    case pipeline::ParamSpec::Type::Bool:
      return "bool";
    case pipeline::ParamSpec::Type::Choice:
      return "choice";
  }
  return "float";
}

nlohmann::json listJson() {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : pipeline::techniques()) {
    const pipeline::TechniqueInfo& info = t->info();
    nlohmann::json params = nlohmann::json::array();
    for (const pipeline::ParamSpec& p : info.params) {
      nlohmann::json j = {{"name", p.name},
                          {"type", typeName(p.type)},
                          {"default", p.default_value},
                          {"doc", p.doc}};
      if (p.type == pipeline::ParamSpec::Type::Int || p.type == pipeline::ParamSpec::Type::Float)
        j["range"] = {p.min, p.max};
      if (p.type == pipeline::ParamSpec::Type::Choice) j["choices"] = p.choices;
      params.push_back(std::move(j));
    }
    list.push_back({{"id", info.id},
                    {"title", info.title},
                    {"reference", info.reference},
                    {"weighs_emission", t->weighsEmission()},
                    {"sums_opacity", t->sumsOpacity()},
                    {"samples_disk_lights", t->samplesDiskLights()},
                    {"parameters", std::move(params)}});
  }
  return {{"penumbra", pipeline::buildInfoJson()}, {"techniques", std::move(list)}};
}

const char* lightTypeName(pipeline::LightType t) {
  return t == pipeline::LightType::Sphere ? "sphere"
         : t == pipeline::LightType::Rect ? "rect"
                                          : "disk";
}

nlohmann::json vec3(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

nlohmann::json infoJson(const pipeline::Scene& s) {
  nlohmann::json lights = nlohmann::json::array();
  for (const pipeline::Light& l : s.lights) {
    nlohmann::json j = {{"type", lightTypeName(l.type)},
                        {"center", vec3(l.center)},
                        {"point", l.isPoint()},
                        {"color", vec3(l.color)},
                        {"intensity", l.intensity}};
    if (l.type != pipeline::LightType::Rect) j["radius"] = l.radius;
    if (l.isPlanar() && !l.isPoint()) j["normal"] = vec3(l.normal());
    if (l.type == pipeline::LightType::Rect) {
      j["half_u"] = vec3(l.half_u);
      j["half_v"] = vec3(l.half_v);
    }
    if (!l.emission.empty()) {
      j["emission"] = {{"images", l.emission.size()},
                       {"frame", l.frame},
                       {"channel", l.emission_channel < 0    ? "luminance"
                                   : l.emission_channel == 0 ? "red"
                                   : l.emission_channel == 1 ? "green"
                                                             : "blue"}};
    }
    lights.push_back(std::move(j));
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const pipeline::SceneObject& o : s.objects) {
    const pipeline::MeshTopology& t = o.topology;
    objects.push_back({{"name", o.name},
                       {"mesh", o.mesh_path},
                       {"triangles", o.mesh.triangles.size()},
                       {"vertices", t.vertices},
                       {"casts", o.casts},
                       {"receives", o.receives},
                       {"opacity", o.opacity},
                       {"closed", t.closed()},
                       {"boundary_edges", t.boundary_edges},
                       {"nonmanifold_edges", t.nonmanifold_edges},
                       {"inconsistent_edges", t.inconsistent_edges},
                       {"degenerate_triangles", t.degenerate_triangles}});
  }
  return {{"penumbra", pipeline::buildInfoJson()},
          {"scene", s.path},
          {"name", s.name},
          {"description", s.description},
          {"resolution", {s.width, s.height}},
          {"frame", s.frame},
          {"camera",
           {{"eye", vec3(s.camera.eye)},
            {"target", vec3(s.camera.target)},
            {"up", vec3(s.camera.up)},
            {"fov_y", s.camera.fov_y_degrees}}},
          {"triangles", s.triangleCount()},
          {"lights", std::move(lights)},
          {"objects", std::move(objects)}};
}

}  // namespace

int runList(bool json) {
  if (json) {
    std::printf("%s\n", listJson().dump(2).c_str());
    return 0;
  }
  for (const auto& t : pipeline::techniques()) {
    const pipeline::TechniqueInfo& info = t->info();
    std::printf("%-10s %s [%s]\n", info.id.c_str(), info.title.c_str(), info.reference.c_str());
    for (const pipeline::ParamSpec& p : info.params)
      std::printf("    %s\n", p.describe().c_str());
  }
  return 0;
}

int runInfo(const std::string& path, std::optional<int> frame, bool json) {
  const pipeline::Scene s = pipeline::loadScene(path, frame);
  if (json) {
    std::printf("%s\n", infoJson(s).dump(2).c_str());
    return 0;
  }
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
