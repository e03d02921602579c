// A shadow technique: an id, what it is, its parameters, and the passes that
// turn the scene and the camera's depth buffer into a visibility buffer V
// for one light (R32F, 1 = lit, 0 = umbra). The render driver (render.hpp)
// owns the depth prepass before and the shading pass after; a technique may
// use the stencil plane and any surfaces of its own, and must leave depth as
// it found it. Techniques are registered in techniques/registry.cpp; one that is not
// written yet simply has no id.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/device.hpp"

namespace pipeline {

struct ParamSpec {
  enum class Type { Int, Float, Bool, Choice };
  std::string name;
  Type type = Type::Float;
  nlohmann::json default_value;
  double min = 0.0, max = 0.0;       // Int and Float
  std::vector<std::string> choices;  // Choice
  std::string doc;
  std::string describe() const;  // "name (int in [1, 64], default 16): doc"
};

// Parameter declarations, by kind: a technique's table reads as a list of
// these (the default must lie in the range or among the choices).
namespace param {
ParamSpec integer(std::string name, int min, int max, int default_value, std::string doc);
ParamSpec number(std::string name, double min, double max, double default_value, std::string doc);
ParamSpec flag(std::string name, bool default_value, std::string doc);
ParamSpec choice(std::string name, std::vector<std::string> choices, std::string default_value,
                 std::string doc);
// A paper technique's `arithmetic` (emulated | exact): `exact_runs` says
// what the twin computes ("the same algorithm per pixel on the CPU in
// double (no tables ...)").
ParamSpec arithmetic(const std::string& exact_runs);
}  // namespace param

struct TechniqueInfo {
  std::string id;
  std::string title;
  std::string reference;  // the paper, or "baseline"
  std::vector<ParamSpec> params;
};

// Parameter values after validation: every declared parameter has a value.
class ParamValues {
 public:
  int integer(const std::string& name) const;
  double number(const std::string& name) const;
  bool boolean(const std::string& name) const;
  std::string choice(const std::string& name) const;
  const nlohmann::json& all() const { return values_; }

 private:
  friend ParamValues resolveParams(const TechniqueInfo&, const nlohmann::json&,
                                   const std::map<std::string, std::string>&, const std::string&,
                                   const std::string&);
  nlohmann::json values_ = nlohmann::json::object();
};

// Defaults, then the scene's `techniques.ID` object, then --set overrides
// ("name=value", value parsed by the parameter's type). Unknown names,
// wrong types and values out of range are InputErrors naming `where` (the
// scene) or `overrides_from` (where the overrides were written: "--set", or
// a golden case's "MANIFEST: CASE set").
ParamValues resolveParams(const TechniqueInfo& info, const nlohmann::json& from_scene,
                          const std::map<std::string, std::string>& overrides,
                          const std::string& where, const std::string& overrides_from = "--set");

struct VisibilityPass {
  const Scene& scene;
  const SceneGeometry& geometry;
  int light = 0;  // index into scene.lights
  raster::Device& device;
  raster::Framebuffer framebuffer;   // depth_stencil = the prepass depth, stencil 0
  raster::ColorSurface& visibility;  // R32F, cleared to 1
  const ParamValues& params;
  PassLog& log;
  // Where a technique that lights every light sample itself puts its
  // direct-light factors (an RGBA32F of diffuse, specular: BlinnPhong's
  // `direct`), which the shading then uses instead of V; null: no such slot.
  std::unique_ptr<raster::ColorSurface>* direct = nullptr;
};

// One of a technique's own counters (PassRecord::technique_counters) that
// counts the pixels its final clamp of V changed, by what V was before it:
// the only sight of the unclamped V the frame keeps (the stress suite's check).
struct ClampCounter {
  enum class Finds { BelowZero, AboveOne, NotFinite };
  std::string name;
  Finds finds = Finds::BelowZero;
};

class Technique {
 public:
  virtual ~Technique() = default;
  virtual const TechniqueInfo& info() const = 0;
  virtual void computeVisibility(VisibilityPass& pass) const = 0;
  // Whether V follows a textured rect light's emission (light_emission.hpp);
  // the others see only the light's shape. stats.json says which.
  virtual bool weighsEmission() const { return false; }
  // Whether V sees a semi-opaque caster's opacity (SceneObject::opacity);
  // the others draw every caster opaque. stats.json says which.
  virtual bool sumsOpacity() const { return false; }
  // Whether a disk light's samples lie on the disk itself; the others see
  // its centre, or (wedge02, ssv03) the sphere of its radius.
  virtual bool samplesDiskLights() const { return false; }
  // The counters of a final clamp of V, when V is clamped (empty: V is
  // what the passes computed, so the buffer itself is the unclamped value).
  virtual std::vector<ClampCounter> clampCounters() const { return {}; }
};

// Every technique that exists, in a fixed order.
const std::vector<std::unique_ptr<Technique>>& techniques();
// nullptr when there is none with this id.
const Technique* findTechnique(const std::string& id);

}  // namespace pipeline
