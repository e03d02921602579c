#include "pipeline/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <utility>

#include <glm/geometric.hpp>

#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"

namespace pipeline {

bool Light::isPoint() const {
  return type != LightType::Rect
             ? radius == 0.0
             : glm::dvec3(half_u) == glm::dvec3(0.0) && glm::dvec3(half_v) == glm::dvec3(0.0);
}

bool Scene::hasSemiOpaqueCaster() const {
  return std::any_of(objects.begin(), objects.end(),
                     [](const SceneObject& o) { return o.casts && o.opacity < 1.0; });
}

glm::dvec3 Light::normal() const {
  return glm::normalize(glm::cross(half_u, half_v));
}

glm::dvec3 Transform::apply(const glm::dvec3& p) const {
  return {m[0] * p.x + m[3] * p.y + m[6] * p.z + t.x, m[1] * p.x + m[4] * p.y + m[7] * p.z + t.y,
          m[2] * p.x + m[5] * p.y + m[8] * p.z + t.z};
}

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const SceneObject& o : objects)
    n += o.mesh.triangles.size();
  return n;
}

namespace {

constexpr double kBig = 1e30;

std::array<double, 9> mul3(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  std::array<double, 9> r{};
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row)
      r[c * 3 + row] = a[row] * b[c * 3] + a[3 + row] * b[c * 3 + 1] + a[6 + row] * b[c * 3 + 2];
  return r;
}

// scale, then rotate (axis, degrees), then translate; or an explicit matrix.
Transform readTransform(const JsonReader& j) {
  j.keys({"scale", "rotate", "translate", "matrix"});
  Transform tf;
  if (j.has("matrix")) {
    if (j.has("scale") || j.has("rotate")) j.fail("'matrix' replaces 'scale' and 'rotate'");
    const JsonReader rows = j["matrix"];
    if (rows.size() != 3) rows.fail("expected three rows [[a, b, c], [d, e, f], [g, h, i]]");
    for (size_t r = 0; r < 3; ++r) {
      const glm::dvec3 row = rows[r].vec3();
      for (int c = 0; c < 3; ++c)
        tf.m[c * 3 + r] = row[c];
    }
  }
  if (j.has("scale")) {
    const JsonReader s = j["scale"];
    glm::dvec3 v;
    if (s.value().is_array()) {
      v = s.vec3();
    } else {
      v = glm::dvec3(s.number(-kBig, kBig));
    }
    if (v.x == 0.0 || v.y == 0.0 || v.z == 0.0) s.fail("a scale of 0 collapses the mesh");
    tf.m = {v.x, 0, 0, 0, v.y, 0, 0, 0, v.z};
  }
  if (j.has("rotate")) {
    const JsonReader r = j["rotate"];
    r.keys({"axis", "degrees"});
    const glm::dvec3 axis = r["axis"].vec3();
    const double len = glm::length(axis);
    if (len == 0.0) r["axis"].fail("the rotation axis is the zero vector");
    const glm::dvec3 a = axis / len;
    const SinCos sc = deterministicSinCos(degreesToRadians(r["degrees"].number(-3600, 3600)));
    const double c = sc.cos, s = sc.sin, C = 1.0 - c;
    // Rodrigues, column-major.
    const std::array<double, 9> rot = {
        c + a.x * a.x * C,       a.y * a.x * C + a.z * s, a.z * a.x * C - a.y * s,
        a.x * a.y * C - a.z * s, c + a.y * a.y * C,       a.z * a.y * C + a.x * s,
        a.x * a.z * C + a.y * s, a.y * a.z * C - a.x * s, c + a.z * a.z * C};
    tf.m = mul3(rot, tf.m);
  }
  if (j.has("translate")) tf.t = j["translate"].vec3();
  return tf;
}

glm::dvec3 readColor(const JsonReader& j) {
  const glm::dvec3 c = j.vec3();
  if (c.x < 0 || c.y < 0 || c.z < 0) j.fail("colour components must be >= 0");
  return c;
}

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? file : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

std::string readText(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such scene file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw InputError(path + ": cannot read");
  return s.str();
}

// One light, or with an RGB emission one per channel that emits.
// `frame` picks the image of an emission sequence; `frame_error` reports
// one past its end.
std::vector<Light> readLight(const JsonReader& j, const std::string& base_dir, int frame,
                             const std::function<void(const std::string&)>& frame_error) {
  j.expectObject();
  Light light;
  const std::string type = j["type"].string();
  if (type == "sphere") {
    j.keys({"type", "center", "radius", "color", "intensity", "emission", "emission_channels"});
    light.type = LightType::Sphere;
    light.radius = j["radius"].number(0.0, kBig);
  } else if (type == "rect") {
    j.keys({"type", "center", "half_u", "half_v", "color", "intensity", "emission",
            "emission_channels"});
    light.type = LightType::Rect;
    light.half_u = j["half_u"].vec3();
    light.half_v = j["half_v"].vec3();
    const bool zu = light.half_u == glm::dvec3(0.0), zv = light.half_v == glm::dvec3(0.0);
    if (zu != zv) j["half_u"].fail("one half-edge is zero: both 0 (a point light) or neither");
    if (!zu && glm::length(glm::cross(light.half_u, light.half_v)) == 0.0) {
      j["half_v"].fail("half_u and half_v are parallel: the rectangle has no area");
    }
    // The techniques place a rect's samples on unit axes, the reference at
    // centre + s half_u + t half_v: the two agree only on a true rectangle.
    const double skew = glm::dot(light.half_u, light.half_v);
    if (!zu && std::fabs(skew) > 1e-9 * glm::length(light.half_u) * glm::length(light.half_v)) {
      j["half_v"].fail("half_u and half_v are not perpendicular (dot " + std::to_string(skew) +
                       "): a rect light is a rectangle");
    }
  } else if (type == "disk") {
    j.keys({"type", "center", "normal", "radius", "color", "intensity", "emission",
            "emission_channels"});  // emission: refused below, with the reason
    light.type = LightType::Disk;
    light.radius = j["radius"].number(0.0, kBig);
    const glm::dvec3 n = j["normal"].vec3();
    const double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len)) j["normal"].fail("the normal has no direction");
    glm::dvec3 t, b;
    orthonormalFrame(n / len, t, b);
    light.half_u = light.radius * t;
    light.half_v = light.radius * b;
  } else {
    j["type"].fail("unknown light type '" + type + "' (expected 'sphere', 'rect' or 'disk')");
  }
  light.center = j["center"].vec3();
  if (j.has("color")) light.color = readColor(j["color"]);
  if (j.has("intensity")) light.intensity = j["intensity"].number(0.0, kBig);
  glm::dvec3 frame_rgb(0.0);  // the frame's sums, for the channel lights' tint
  double frame_luminance = 0.0;
  if (j.has("emission")) {
    const JsonReader e = j["emission"];
    if (light.type != LightType::Rect || light.isPoint())
      e.fail(
          "an emission texture needs a rect light with an area (its texels map to the "
          "rectangle)");
    if (e.value().is_string()) {
      light.emission.push_back(readImageRGBA(resolve(base_dir, e.string())));
    } else {
      if (e.size() == 0) e.fail("an empty texture sequence");
      for (size_t i = 0; i < e.size(); ++i)
        light.emission.push_back(readImageRGBA(resolve(base_dir, e[i].string())));
    }
    for (const ImageRGBA& image : light.emission) {
      double total = 0.0;
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          const float* t = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
          if (!(std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2]) && t[0] >= 0.0f &&
                t[1] >= 0.0f && t[2] >= 0.0f))
            e.fail(image.path + ": texel (" + std::to_string(x) + ", " + std::to_string(y) +
                   ") is negative or not finite");
          total += emissionLuminance(image, x, y);
        }
      }
      if (!(total > 0.0))
        e.fail(image.path + " is black everywhere (the light would emit nothing)");
    }
    if (light.emission.size() > 1) {
      if (std::cmp_greater_equal(frame, light.emission.size())) {
        frame_error("the emission sequence has " + std::to_string(light.emission.size()) +
                    " frames (0-" + std::to_string(light.emission.size() - 1) + ")");
      }
      light.frame = frame;
    }
    const ImageRGBA& image = light.emissionImage();
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const float* t = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
        frame_luminance += emissionLuminance(image, x, y);
        frame_rgb += glm::dvec3(t[0], t[1], t[2]);
      }
    }
  }
  std::string channels = "luminance";
  if (j.has("emission_channels")) {
    channels = j["emission_channels"].string();
    if (channels != "luminance" && channels != "rgb")
      j["emission_channels"].fail("'" + channels + "' is neither 'luminance' nor 'rgb'");
    if (light.emission.empty()) j["emission_channels"].fail("there is no emission");
  }
  if (channels == "luminance") return {light};
  // The frame's mean per channel over its mean luminance: the channel
  // lights' tint, so that a uniform white image is the light without one.
  std::vector<Light> per_channel;
  for (int c = 0; c < 3; ++c) {
    if (!(frame_rgb[c] > 0.0)) continue;  // a channel without emission: no light
    Light l = light;
    l.emission_channel = c;
    l.color = glm::dvec3(0.0);
    l.color[c] = light.color[c] * frame_rgb[c] / frame_luminance;
    per_channel.push_back(std::move(l));
  }
  return per_channel;
}

Material readMaterial(const JsonReader& j, const std::string& base_dir) {
  j.keys({"diffuse", "specular", "shininess", "texture"});
  Material m;
  if (j.has("diffuse")) m.diffuse = readColor(j["diffuse"]);
  if (j.has("specular")) m.specular = readColor(j["specular"]);
  if (j.has("shininess")) m.shininess = j["shininess"].integer(0, 4096);
  if (j.has("texture")) {
    m.texture_path = resolve(base_dir, j["texture"].string());
    m.texture = readImageRGBA(m.texture_path);
  }
  return m;
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& where, const std::string& base_dir,
                 std::optional<int> frame, const std::string& frame_from) {
  const nlohmann::json doc = parseJson(text, where);
  const JsonReader root(doc, where);
  root.keys({"name", "description", "resolution", "camera", "ambient", "background", "frame",
             "lights", "objects", "techniques"});
  Scene scene;
  scene.path = where;
  if (root.has("name")) scene.name = root["name"].string();
  if (root.has("description")) scene.description = root["description"].string();
  if (root.has("resolution")) {
    const JsonReader r = root["resolution"];
    if (r.size() != 2) r.fail("expected [width, height]");
    scene.width = r[0].integer(1, kMaxSceneSize);
    scene.height = r[1].integer(1, kMaxSceneSize);
  }

  const JsonReader cam = root["camera"];
  cam.keys({"eye", "target", "up", "fov_y", "near", "far"});
  scene.camera.eye = cam["eye"].vec3();
  scene.camera.target = cam["target"].vec3();
  if (cam.has("up")) scene.camera.up = cam["up"].vec3();
  if (scene.camera.eye == scene.camera.target) cam["target"].fail("the camera looks at its eye");
  if (glm::length(glm::cross(scene.camera.target - scene.camera.eye, scene.camera.up)) == 0.0) {
    cam["up"].fail("parallel to the view direction");
  }
  if (cam.has("fov_y")) scene.camera.fov_y_degrees = cam["fov_y"].number(1e-3, 179.0);
  if (cam.has("near")) scene.camera.near = cam["near"].number(1e-9, kBig);
  if (cam.has("far")) scene.camera.far = cam["far"].number(1e-9, kBig);
  if (scene.camera.far <= scene.camera.near) cam["far"].fail("must be greater than near");

  if (root.has("ambient")) scene.ambient = readColor(root["ambient"]);
  if (root.has("background")) scene.background = readColor(root["background"]);
  if (root.has("frame")) scene.frame = root["frame"].integer(0, kMaxFrame);
  if (frame) {
    if (*frame < 0 || *frame > kMaxFrame)
      throw InputError(where + ": frame " + std::to_string(*frame) + " is outside 0-" +
                       std::to_string(kMaxFrame));
    scene.frame = *frame;
  }

  const JsonReader lights = root["lights"];
  if (lights.size() == 0) lights.fail("a scene needs at least one light");
  for (size_t i = 0; i < lights.size(); ++i) {
    const JsonReader light = lights[i];
    auto frame_error = [&](const std::string& what) {
      if (frame) {
        throw InputError(where + ": frame " + std::to_string(scene.frame) + " (" + frame_from +
                         "): " + light.path() + ": " + what);
      }
      light["emission"].fail("frame " + std::to_string(scene.frame) + ": " + what);
    };
    for (Light& l : readLight(light, base_dir, scene.frame, frame_error))
      scene.lights.push_back(std::move(l));
  }

  const JsonReader objects = root["objects"];
  if (objects.size() == 0) objects.fail("a scene needs at least one object");
  std::map<std::string, TriangleMesh> meshes;  // each file decoded once
  for (size_t i = 0; i < objects.size(); ++i) {
    const JsonReader o = objects[i];
    o.keys({"name", "mesh", "transform", "material", "casts", "receives", "opacity"});
    SceneObject obj;
    obj.name = o.has("name") ? o["name"].string() : "object" + std::to_string(i);
    obj.mesh_path = resolve(base_dir, o["mesh"].string());
    if (o.has("transform")) obj.transform = readTransform(o["transform"]);
    if (o.has("material")) obj.material = readMaterial(o["material"], base_dir);
    if (o.has("casts")) obj.casts = o["casts"].boolean();
    if (o.has("receives")) obj.receives = o["receives"].boolean();
    if (o.has("opacity")) obj.opacity = o["opacity"].number(0.0, 1.0);
    auto it = meshes.find(obj.mesh_path);
    if (it == meshes.end()) it = meshes.emplace(obj.mesh_path, loadMesh(obj.mesh_path)).first;
    obj.mesh = it->second;
    if (!obj.material.texture_path.empty() && obj.mesh.uvs.empty()) {
      o["material"]["texture"].fail("the mesh " + obj.mesh_path + " has no texture coordinates");
    }
    // World space: in double, rounded once to float (SCENE.md).
    for (glm::vec3& p : obj.mesh.positions)
      p = glm::vec3(obj.transform.apply(glm::dvec3(p)));
    validateMesh(obj.mesh,
                 where + ": " + o.path() + " (" + obj.mesh_path + " after its transform)");
    obj.topology = analyzeTopology(obj.mesh);
    scene.objects.push_back(std::move(obj));
  }

  if (root.has("techniques")) {
    const JsonReader t = root["techniques"];
    t.expectObject();
    for (const auto& [id, params] : t.value().items()) {
      JsonReader(params, where, t.path() + "." + id).expectObject();
      scene.parameters[id] = params;
    }
  }
  return scene;
}

Scene loadScene(const std::string& path, std::optional<int> frame, const std::string& frame_from) {
  const std::string text = readText(path);
  return parseScene(text, path, std::filesystem::path(path).parent_path().string(), frame,
                    frame_from);
}

}  // namespace pipeline
