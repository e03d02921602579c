// A scene as penumbra renders it: camera, resolution, lights, objects with
// their meshes already transformed to world space, and per-technique
// parameters. Loaded from a JSON scene file (docs/scenes.md gives the format)
// by loadScene, which validates everything: any problem is an InputError
// naming the file and the JSON path (`lights[0].radius`), and an unknown key
// names the nearest valid one.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "pipeline/mesh/mesh.hpp"

namespace pipeline {

inline constexpr int kMaxSceneSize = 8192;  // width and height, as raster::kMaxSurfaceSize
inline constexpr int kMaxFrame = 1 << 20;   // the largest animation frame index

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 1.0}, target{0.0}, up{0.0, 1.0, 0.0};
  double fov_y_degrees = 45.0;  // gluPerspective semantics
  double near = 0.1, far = 100.0;
};

// An RGB image read with OpenImageIO (light emission, material textures).
struct ImageRGBA {
  std::string path;
  int width = 0, height = 0;
  std::vector<float> rgba;  // row 0 at the top, 4 floats per texel
};

// Sphere: a ball of `radius` (its samples on the disk facing each point);
// Rect: centre +- half_u +- half_v; Disk: a flat disk of `radius` facing
// its normal, held as half_u = radius t, half_v = radius b with t, b the
// Duff et al. frame of the normal (light_samples.hpp's orthonormalFrame),
// so that code of fixed-frame lights serves rects and disks alike.
enum class LightType { Sphere, Rect, Disk };

struct Light {
  LightType type = LightType::Sphere;
  glm::dvec3 center{0.0};
  double radius = 0.0;                  // sphere, disk; 0 = point light
  glm::dvec3 half_u{0.0}, half_v{0.0};  // rect: centre +- half_u +- half_v; disk: its frame

  glm::dvec3 color{1.0};
  double intensity = 1.0;
  std::vector<ImageRGBA> emission;  // optional texture, or a sequence (animated)
  int frame = 0;                    // the emission image in use (the scene's frame, or 0)
  const ImageRGBA& emissionImage() const { return emission.at(static_cast<size_t>(frame)); }
  // Which of the emission's values weigh the light: -1 its luminance, or
  // channel 0-2 of it for one of the three lights an RGB emission becomes.
  int emission_channel = -1;
  bool isPoint() const;
  // Whether the light's samples lie in one plane of its own (rect, disk),
  // not on a disk turned towards each point (sphere).
  bool isPlanar() const { return type != LightType::Sphere; }
  glm::dvec3 normal() const;  // rect, disk: normalize(half_u x half_v)
};

struct Material {
  glm::dvec3 diffuse{0.8};
  glm::dvec3 specular{0.0};
  int shininess = 32;  // Blinn-Phong exponent, an integer in [0, 4096]
  std::string texture_path;
  ImageRGBA texture;  // loaded when texture_path is set; modulates diffuse
};

// Affine object-to-world transform, column-major 3x4 in double:
// p' = M p + t, applied in double and rounded once to float.
struct Transform {
  std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
  glm::dvec3 t{0.0};
  glm::dvec3 apply(const glm::dvec3& p) const;
};

struct SceneObject {
  std::string name;
  std::string mesh_path;  // as resolved (relative to the scene file)
  Transform transform;
  Material material;
  bool casts = true, receives = true;
  double opacity = 1.0;  // < 1: a semi-opaque occluder
  TriangleMesh mesh;     // world space
  MeshTopology topology;
};

struct Scene {
  std::string path;  // the scene file ("" when parsed from a string)
  std::string name, description;
  int width = 512, height = 512;
  Camera camera;
  glm::dvec3 ambient{0.1};
  glm::dvec3 background{0.0};
  // The animation frame: which image of every light's emission sequence is
  // used (a single image is every frame's).
  int frame = 0;
  std::vector<Light> lights;
  std::vector<SceneObject> objects;
  // Technique id -> parameter name -> value, as written; each technique
  // validates its own (technique.hpp).
  std::map<std::string, nlohmann::json> parameters;

  size_t triangleCount() const;
  // Whether some caster has an opacity below 1.
  bool hasSemiOpaqueCaster() const;
};

// Meshes and images are resolved relative to base_dir. `frame`, when set,
// replaces the scene's "frame" (given by `frame_from`: the command line's
// --frame, a golden case's "frame"); a frame past a sequence's end is an
// InputError naming the light, its length and where the frame came from.
Scene loadScene(const std::string& path, std::optional<int> frame = std::nullopt,
                const std::string& frame_from = "--frame");
Scene parseScene(const std::string& text, const std::string& where, const std::string& base_dir,
                 std::optional<int> frame = std::nullopt,
                 const std::string& frame_from = "--frame");

}  // namespace pipeline
