// libFuzzer target: any bytes as a scene and a technique configuration,
// rendered at 16 x 16, so the whole pipeline is fuzzed, not only the
// loaders. The bytes choose 1 to 4 casters (boxes, spheres, a loose
// triangle, any of them degenerate), a light (sphere, rect or disk), the
// camera, the technique and each parameter within its declared range (the
// costly ones capped: map sizes, sample counts, passes). What must hold: the
// render ends normally or in one InputError (a combination the technique
// refuses, said in a line); V is finite everywhere and, where nothing
// clamps, in [0, 1] (stress_run.hpp's unclampedCounts). Anything else —
// another exception, a crash, a broken invariant — aborts: a finding.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include <glm/common.hpp>

#include "pipeline/frame/render.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/stress/stress_cases.hpp"
#include "pipeline/stress/stress_run.hpp"

namespace {

using glm::dvec3;

// Coordinates mostly of the scene's size, sometimes huge or tiny.
double coordinate(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0:
      return in.ConsumeFloatingPointInRange(-1e6, 1e6);
    case 1:
      return in.ConsumeFloatingPointInRange(-1e-6, 1e-6);
    default:
      return in.ConsumeFloatingPointInRange(-3.0, 3.0);
  }
}

dvec3 point(FuzzedDataProvider& in) {
  const double x = coordinate(in), y = coordinate(in);
  return {x, y, coordinate(in)};
}

pipeline::TriangleMesh caster(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 2)) {
    case 0: {
      const dvec3 half = glm::abs(point(in));
      return pipeline::placedMesh(pipeline::makeBox(1, 1, 1), half, point(in));
    }
    case 1: {
      const int subdivisions = in.ConsumeIntegralInRange(0, 2);
      const double radius = std::abs(coordinate(in));
      return pipeline::placedMesh(pipeline::makeIcosphere(subdivisions), dvec3(radius), point(in));
    }
    default: {
      pipeline::TriangleMesh t;
      t.positions = {glm::vec3(point(in)), glm::vec3(point(in)), glm::vec3(point(in))};
      t.triangles = {{0, 1, 2}};
      return t;
    }
  }
}

pipeline::Light light(FuzzedDataProvider& in) {
  const dvec3 centre = point(in);
  pipeline::Light l = pipeline::stressSphereLight(centre, std::abs(coordinate(in)));
  const int type = in.ConsumeIntegralInRange(0, 2);
  if (type == 1) {
    l.type = pipeline::LightType::Rect;
    l.half_u = point(in);
    l.half_v = point(in);
  } else if (type == 2) {
    l.type = pipeline::LightType::Disk;
    l.half_u = dvec3(l.radius, 0.0, 0.0);
    l.half_v = dvec3(0.0, 0.0, l.radius);
  }
  return l;
}

// Caps on the parameters whose cost grows with their value.
int capped(const std::string& name, int max) {
  static const std::map<std::string, int> caps = {
      {"map_size", 64},    {"samples", 16},     {"passes", 8},  {"table_size", 64},
      {"line_lut", 64},    {"sector_lut", 16},  {"split", 2},   {"margin", 8},
      {"acute_wedges", 2}, {"fill_refused", 2}, {"targets", 4}, {"k", 1024}};
  const auto it = caps.find(name);
  return it == caps.end() ? max : std::min(max, it->second);
}

std::string paramValue(FuzzedDataProvider& in, const pipeline::ParamSpec& p) {
  using Type = pipeline::ParamSpec::Type;
  switch (p.type) {
    case Type::Int:
      return std::to_string(in.ConsumeIntegralInRange(static_cast<int>(p.min),
                                                      capped(p.name, static_cast<int>(p.max))));
    case Type::Float:
      return std::to_string(in.ConsumeFloatingPointInRange(p.min, p.max));
    case Type::Bool:
      return in.ConsumeBool() ? "true" : "false";
    case Type::Choice:
      return p.choices.at(in.ConsumeIntegralInRange<size_t>(0, p.choices.size() - 1));
  }
  return "";
}

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "render fuzz: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  pipeline::Scene scene = pipeline::stressGround("fuzz", light(in));
  scene.width = scene.height = 16;
  scene.camera.eye = point(in);
  scene.camera.target = point(in);  // the order of the bytes: one statement each
  scene.camera.fov_y_degrees = in.ConsumeFloatingPointInRange(10.0, 120.0);
  scene.camera.near = in.ConsumeFloatingPointInRange(1e-3, 1.0);
  scene.camera.far = scene.camera.near * in.ConsumeFloatingPointInRange(2.0, 1e4);
  const int casters = in.ConsumeIntegralInRange(1, 4);
  try {
    for (int i = 0; i < casters; ++i)
      pipeline::addStressObject(scene, "caster" + std::to_string(i), caster(in), true,
                                in.ConsumeBool());
  } catch (const pipeline::InputError&) {
    return 0;  // a mesh that is not finite after its transform: not a scene
  }
  const auto& all = pipeline::techniques();
  const pipeline::Technique& t = *all.at(in.ConsumeIntegralInRange<size_t>(0, all.size() - 1));
  pipeline::StressConfig config{t.info().id, {}};
  for (const pipeline::ParamSpec& p : t.info().params)
    if (in.ConsumeBool()) config.set[p.name] = paramValue(in, p);
  pipeline::RenderOptions o;
  o.technique = config.technique;
  o.overrides = config.set;
  o.threads = 1;
  try {
    const pipeline::RenderResult r = pipeline::render(scene, o);
    const pipeline::UnclampedCounts u = pipeline::unclampedCounts(config, r);
    if (u.not_finite > 0) finding(config.label() + ": V not finite at some pixel");
    if (u.check == pipeline::RangeCheck::Buffer && u.below_zero + u.above_one > 0)
      finding(config.label() + ": V outside [0, 1] where nothing clamps");
  } catch (const pipeline::InputError&) {
    return 0;  // refused, in one line
  } catch (const std::exception& e) {
    finding(config.label() + ": threw " + e.what());
  }
  return 0;
}
