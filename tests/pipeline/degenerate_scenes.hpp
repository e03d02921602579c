// The degenerate configurations every soft-shadow technique's robustness
// test renders (an issue's list): an edge along the direction to the light,
// edges crossing the light with the light inside a caster's bounds, a rect
// light through a caster, the light in a face's plane, a receiver coplanar
// with a wedge plane, and a plain rect light.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pipeline/scene/scene.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace testing_support {

inline std::string objectJson(const std::string& mesh, const std::string& transform,
                              bool receives = true) {
  return R"({"mesh": ")" + dataPath("meshes/" + mesh) + R"(", "receives": )" +
         (receives ? "true" : "false") + R"(, "transform": )" + transform + "}";
}

inline pipeline::Scene robustnessScene(const std::string& light, const std::string& objects) {
  return pipeline::parseScene(R"({
    "camera": {"eye": [0.0, 3.0, 5.0], "target": [0.0, 0.3, 0.0], "up": [0.0, 1.0, 0.0],
               "fov_y": 50.0, "near": 0.05, "far": 50.0},
    "lights": [)" + light + R"(], "objects": [)" +
                                  objects + R"(]})",
                              "robustness", "/");
}

inline std::vector<std::pair<const char*, pipeline::Scene>> degenerateScenes() {
  const std::string ground = objectJson("plane.drc", R"({"scale": 1.0})");
  return {
      // A vertical edge of the plate points straight at the light.
      {"edge parallel to the light",
       robustnessScene(
           R"({"type": "sphere", "center": [0.5, 3.0, 0.02], "radius": 0.3})",
           objectJson("box.drc", R"({"scale": [0.5, 0.5, 0.02], "translate": [0, 0.8, 0]})") + "," +
               ground)},
      // The light sits in the torus's hole and overlaps its tube.
      {"edges crossing the light, light inside the caster's bounds",
       robustnessScene(
           R"({"type": "sphere", "center": [0.0, 0.6, 0.0], "radius": 0.45})",
           objectJson("torus.drc", R"({"scale": 1.0, "translate": [0, 0.6, 0]})") + "," + ground)},
      {"rect light through a caster",
       robustnessScene(
           R"({"type": "rect", "center": [0.0, 0.8, 0.0], "half_u": [0.8, 0.0, 0.0], "half_v": [0.0, 0.0, 0.2]})",
           objectJson("box.drc", R"({"scale": 0.3, "translate": [0, 0.8, 0]})") + "," + ground)},
      {"light in a face's plane",
       robustnessScene(
           R"({"type": "sphere", "center": [2.0, 1.02, 0.0], "radius": 0.3})",
           objectJson("box.drc", R"({"scale": [0.5, 0.02, 0.5], "translate": [0, 1.0, 0]})") + "," +
               ground)},
      // The light touches the ground and a plate stands on it: the wedges
      // of its bottom edge have the ground as a plane.
      {"receiver coplanar with a wedge plane",
       robustnessScene(
           R"({"type": "sphere", "center": [1.5, 0.3, 0.0], "radius": 0.3})",
           objectJson("box.drc", R"({"scale": [0.02, 0.4, 0.5], "translate": [0, 0.4, 0]})") + "," +
               ground)},
      {"rect light",
       robustnessScene(
           R"({"type": "rect", "center": [0.3, 3.0, 0.0], "half_u": [0.3, 0.0, 0.0], "half_v": [0.0, 0.0, 0.2]})",
           objectJson("box.drc", R"({"scale": 0.3, "translate": [0, 0.8, 0]})") + "," + ground)},
  };
}

}  // namespace testing_support
