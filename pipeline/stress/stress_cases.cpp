#include "pipeline/stress/stress_cases.hpp"

#include <functional>

#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"
#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"

namespace pipeline {

// The mesh mapped p -> p * scale + offset in double, rounded once to float.
TriangleMesh placedMesh(TriangleMesh mesh, const glm::dvec3& scale, const glm::dvec3& offset) {
  for (glm::vec3& p : mesh.positions)
    p = glm::vec3(glm::dvec3(p) * scale + offset);
  return mesh;
}

// A one-sided square in the plane y, facing +y, over [x0, x1] x [z0, z1].
TriangleMesh stressSquare(double x0, double z0, double x1, double z1, double y) {
  TriangleMesh m;
  m.positions = {glm::vec3(glm::dvec3(x0, y, z0)), glm::vec3(glm::dvec3(x0, y, z1)),
                 glm::vec3(glm::dvec3(x1, y, z1)), glm::vec3(glm::dvec3(x1, y, z0))};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

void addStressObject(Scene& scene, const std::string& name, TriangleMesh mesh, bool casts,
                     bool receives) {
  SceneObject o;
  o.name = name;
  o.mesh_path = "(stress: " + name + ")";
  o.casts = casts;
  o.receives = receives;
  o.material.diffuse = casts ? glm::dvec3(0.7, 0.4, 0.3) : glm::dvec3(0.6, 0.65, 0.7);
  validateMesh(mesh, "stress case object " + name);
  o.topology = analyzeTopology(mesh);
  o.mesh = std::move(mesh);
  scene.objects.push_back(std::move(o));
}

Light stressSphereLight(const glm::dvec3& center, double radius) {
  Light l;
  l.center = center;
  l.radius = radius;
  return l;
}

// The frame every case starts from: a 6 x 6 ground (a receiver that casts
// nothing) seen from above and in front, and one sphere light.
Scene stressGround(const std::string& name, const Light& light) {
  Scene s;
  s.name = name;
  s.width = s.height = 128;
  s.camera.eye = {0.0, 3.0, 5.0};
  s.camera.target = {0.0, 0.3, 0.0};
  s.camera.fov_y_degrees = 50.0;
  s.camera.near = 0.05;
  s.camera.far = 50.0;
  s.lights.push_back(light);
  addStressObject(s, "ground", stressSquare(-3.0, -3.0, 3.0, 3.0, 0.0), false, true);
  return s;
}

namespace {

using glm::dvec3;

// Every case's casters also receive.
void addObject(Scene& scene, const std::string& name, TriangleMesh mesh) {
  addStressObject(scene, name, std::move(mesh), true, true);
}

TriangleMesh plateMesh() {
  return placedMesh(makeBox(1, 1, 1), {0.5, 0.02, 0.5}, {0.0, 0.8, 0.0});
}

Scene plate() {
  Scene s = stressGround("plate", stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  addObject(s, "plate", plateMesh());
  return s;
}

// A wall whose vertical edge (x = 0.5, z = 0.02) points along y: with the
// light's centre on that line, the edge is parallel to the light direction.
Scene wallEdge(const std::string& name, double light_x) {
  Scene s = stressGround(name, stressSphereLight({light_x, 3.0, 0.02}, 0.3));
  addObject(s, "wall", placedMesh(makeBox(1, 1, 1), {0.5, 0.5, 0.02}, {0.0, 0.8, 0.0}));
  return s;
}

Scene lightInsideBounds() {
  Scene s = stressGround("light_inside_caster_bounds", stressSphereLight({0.0, 0.6, 0.0}, 0.5));
  addObject(s, "torus", placedMesh(makeTorus(0.6, 0.15, 48, 16), {1, 1, 1}, {0.0, 0.6, 0.0}));
  return s;
}

Scene lightTouchingReceiver() {
  Scene s = stressGround("light_touching_receiver", stressSphereLight({1.2, 0.3, 0.0}, 0.3));
  addObject(s, "wall", placedMesh(makeBox(1, 1, 1), {0.02, 0.4, 0.5}, {0.0, 0.4, 0.0}));
  return s;
}

Scene coplanar() {
  Scene s = stressGround("coplanar_caster_receiver", stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  addObject(s, "floor_tile", stressSquare(-0.8, -0.8, 0.2, 0.2, 0.0));
  addObject(s, "plate", plateMesh());
  return s;
}

// A prism of a 0.05-degree apex (every face a sliver), and a plate with a
// triangle of three equal corners, one of a repeated corner and one of
// three collinear points appended.
Scene slivers() {
  Scene s = stressGround("slivers_and_zero_area", stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  addObject(s, "sliver_prism",
            placedMesh(makeAcutePrism(0.05, 1.2, 0.05), {1, 1, 1}, {-0.9, 0.7, 0.3}));
  TriangleMesh box = placedMesh(makeBox(1, 1, 1), {0.3, 0.02, 0.3}, {0.2, 1.0, -0.3});
  const auto n = static_cast<uint32_t>(box.positions.size());
  box.positions.push_back((box.positions[0] + box.positions[1]) * 0.5f);
  box.triangles.push_back({0, 0, 0});
  box.triangles.push_back({1, 1, 2});
  box.triangles.push_back({0, n, 1});
  addObject(s, "zero_area_plate", box);
  return s;
}

Scene openMesh() {
  Scene s = stressGround("open_mesh", stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  TriangleMesh cup = placedMesh(makeBox(1, 1, 1), {0.4, 0.2, 0.4}, {0.0, 0.8, 0.0});
  std::erase_if(cup.triangles, [&](const std::array<uint32_t, 3>& t) {
    return cup.positions[t[0]].y > 0.9f && cup.positions[t[1]].y > 0.9f &&
           cup.positions[t[2]].y > 0.9f;
  });
  addObject(s, "cup", cup);
  return s;
}

// Three one-sided quads on one edge, 120 degrees apart: an edge of six
// triangles.
Scene nonmanifold() {
  Scene s = stressGround("nonmanifold_fin", stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  TriangleMesh fin;
  fin.positions = {glm::vec3(0.0f, 0.5f, 0.0f), glm::vec3(0.0f, 1.1f, 0.0f)};
  const dvec3 dirs[3] = {
      {0.4, 0.0, 0.0}, {-0.2, 0.0, 0.34641016151377546}, {-0.2, 0.0, -0.34641016151377546}};
  for (const dvec3& d : dirs) {
    const auto k = static_cast<uint32_t>(fin.positions.size());
    fin.positions.emplace_back(dvec3(0.0, 0.5, 0.0) + d);
    fin.positions.emplace_back(dvec3(0.0, 1.1, 0.0) + d);
    fin.triangles.push_back({0, k, k + 1});
    fin.triangles.push_back({0, k + 1, 1});
  }
  addObject(s, "fin", fin);
  return s;
}

// The shipped teapot with no vertex shared: every triangle its own three
// corners (a triangle soup, as an unwelded OBJ), casting.
Scene teapotUnwelded() {
  Scene s = stressGround("teapot_unwelded", stressSphereLight({1.5, 3.0, 1.0}, 0.3));
  const TriangleMesh welded = loadMesh(meshDirectory() + "/teapot.drc");
  TriangleMesh soup;
  for (const auto& t : welded.triangles) {
    const auto k = static_cast<uint32_t>(soup.positions.size());
    for (uint32_t v : t)
      soup.positions.push_back(welded.positions[v]);
    soup.triangles.push_back({k, k + 1, k + 2});
  }
  addObject(s, "teapot", placedMesh(soup, {0.04, 0.04, 0.04}, {0.0, 0.3, 0.0}));
  return s;
}

// The eye under the plate, looking at the ground beyond it: inside the hard
// shadow volume (in_wedge: under the plate's edge, inside its penumbra wedge).
Scene eyeUnderPlate(const std::string& name, const dvec3& eye) {
  Scene s = stressGround(name, stressSphereLight({0.0, 3.0, 0.0}, 0.3));
  addObject(s, "plate", placedMesh(makeBox(1, 1, 1), {0.5, 0.02, 0.5}, {0.0, 0.8, 0.0}));
  s.camera.eye = eye;
  s.camera.target = {eye.x, 0.0, 2.0};
  return s;
}

// n thin plates stacked 0.01 apart, each shifted a little, so that every
// one of them covers the same ground: depth complexity n.
Scene stackedPlates(const std::string& name, int n) {
  Scene s = stressGround(name, stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  for (int i = 0; i < n; ++i) {
    const double shift = 0.002 * (i % 7) - 0.006;
    addObject(s, "plate" + std::to_string(i),
              placedMesh(makeBox(1, 1, 1), {0.3, 0.003, 0.3}, {shift, 0.5 + 0.01 * i, -shift}));
  }
  return s;
}

// The light near the horizon and the eye close to the ground: long
// shadows seen at a grazing angle.
Scene grazing() {
  Scene s = stressGround("grazing_receiver", stressSphereLight({3.0, 0.35, 0.0}, 0.1));
  addObject(s, "box", placedMesh(makeBox(1, 1, 1), {0.15, 0.15, 0.15}, {0.8, 0.15, 0.0}));
  s.camera.eye = {-2.5, 0.08, 0.3};
  s.camera.target = {0.0, 0.0, 0.0};
  return s;
}

Scene lightOfRadius(const std::string& name, double radius, double height) {
  Scene s = stressGround(name, stressSphereLight({0.3, height, 0.2}, radius));
  addObject(s, "plate", placedMesh(makeBox(1, 1, 1), {0.3, 0.02, 0.3}, {0.0, 0.8, 0.0}));
  return s;
}

Scene millionTriangles() {
  Scene s = stressGround("million_triangles", stressSphereLight({0.5, 3.0, 0.2}, 0.3));
  addObject(s, "sphere", placedMesh(makeIcosphere(8), {0.3, 0.3, 0.3}, {0.0, 0.8, 0.0}));
  return s;
}

struct CaseDef {
  StressCaseInfo info;
  std::function<Scene()> build;
};

Scene renamed(Scene s, const std::string& name) {
  s.name = name;
  return s;
}

const std::vector<CaseDef>& caseDefs() {
  static const std::vector<CaseDef> defs = {
      {{"plate",
        "the control: a plate over the ground under a sphere light; every other case's error is "
        "judged against each technique's here",
        true},
       plate},
      {{"edge_toward_light",
        "a vertical edge whose line passes through the light's centre: a silhouette edge parallel "
        "to the light direction (zero-width wedges and side planes; wedge02 drops it within "
        "parallel_degrees)",
        true},
       [] { return wallEdge("edge_toward_light", 0.5); }},
      {{"edge_line_through_light",
        "the same edge 0.1 off the light's centre, inside its radius: the edge's line crosses the "
        "light (wedges whose front and back planes meet inside the light)",
        false},
       [] { return wallEdge("edge_line_through_light", 0.6); }},
      {{"light_inside_caster_bounds",
        "the light in a torus's hole, overlapping its tube: silhouette edges of every orientation "
        "around the light, light samples inside the caster",
        true},
       lightInsideBounds},
      {{"light_touching_receiver",
        "the light touching the ground beside a wall standing on it: the receiver passes through "
        "the light, the wedges of the wall's bottom edge lie in the ground's plane",
        false},
       lightTouchingReceiver},
      {{"coplanar_caster_receiver",
        "a one-sided square caster lying in the ground's plane under a plate: every ground point "
        "under it is on a caster (z-fighting of the shadow tests)",
        true},
       coplanar},
      {{"slivers_and_zero_area",
        "a prism of a 0.05-degree apex (every face a sliver) and a plate with triangles of zero "
        "area appended (three equal corners, a repeated corner, three collinear points)",
        true},
       slivers},
      {{"open_mesh",
        "a box with its top removed (an open cup, 4 boundary edges): shadow-volume counts of open "
        "meshes are not closed",
        true},
       openMesh},
      {{"nonmanifold_fin",
        "three one-sided quads on one edge: a non-manifold edge of six triangles, and boundary "
        "edges",
        false},
       nonmanifold},
      {{"teapot_unwelded",
        "the Utah teapot as a triangle soup (no vertex shared, as an unwelded OBJ), casting: "
        "adjacency only through welding by position, open at its lid and spout",
        false},
       teapotUnwelded},
      {{"eye_in_shadow_volume",
        "the eye under the plate, inside its hard shadow volume: z-pass counts start at 1 "
        "(hard-sv's auto picks z-fail)",
        true},
       [] {
         return eyeUnderPlate("eye_in_shadow_volume", {0.0, 0.4, 0.3});
       }},
      {{"eye_in_wedge",
        "the eye under the plate's edge, inside the edge's penumbra wedge: the wedges' near faces "
        "are behind the eye",
        false},
       [] {
         return eyeUnderPlate("eye_in_wedge", {0.55, 0.4, 0.0});
       }},
      {{"casters_64",
        "64 plates stacked 0.01 apart over one ground region: depth complexity 64 (ssv03's 5 carry "
        "bits hold 31 overlapping terms a channel; dcs08's counter base must grow)",
        true},
       [] { return stackedPlates("casters_64", 64); }},
      {{"casters_256",
        "256 stacked plates: depth complexity 256, past the 8-bit stencil's range and every packed "
        "counter's",
        false},
       [] { return stackedPlates("casters_256", 256); }},
      {{"grazing_receiver",
        "the light 0.35 above the ground 3 away and the eye 0.08 above it: long shadows seen "
        "edge-on (grazing angles for depth bias and receiver positions)",
        true},
       grazing},
      {{"tiny_light",
        "a sphere light of radius 1e-6: every soft technique should give the hard shadow (wedges "
        "of zero width, d_max 0)",
        true},
       [] { return lightOfRadius("tiny_light", 1e-6, 3.0); }},
      {{"light_larger_than_caster",
        "a light of radius 1.5 over a plate of 0.6: no umbra anywhere (the silhouette from the "
        "light's centre is not the one its edges see)",
        false},
       [] { return lightOfRadius("light_larger_than_caster", 1.5, 4.0); }},
      {{"coordinates_1e6",
        "the plate scene scaled by 1e6: coordinates around 1e6 (snapping and depth are scale-free; "
        "absolute epsilons are not)",
        false},
       [] { return renamed(transformedScene(plate(), 1e6, {}), "coordinates_1e6"); }},
      {{"translated_1e5",
        "the plate scene moved 1e5 from the origin (by (6e4, 8e4, 0)): float32 positions keep "
        "1/128 of a unit there",
        true},
       [] {
         return renamed(transformedScene(plate(), 1.0, {6e4, 8e4, 0.0}), "translated_1e5");
       }},
      {{"million_triangles",
        "a sphere of 1,310,720 triangles (an icosphere split 8 times): per-edge work and memory at "
        "1M triangles",
        false},
       millionTriangles},
  };
  return defs;
}

}  // namespace

std::vector<StressCaseInfo> stressCaseList() {
  std::vector<StressCaseInfo> list;
  for (const CaseDef& d : caseDefs())
    list.push_back(d.info);
  return list;
}

StressCase makeStressCase(const std::string& name) {
  std::vector<std::string> names;
  for (const CaseDef& d : caseDefs()) {
    if (d.info.name == name) {
      Scene scene = d.build();
      scene.description = d.info.intent;
      return {d.info.name, d.info.intent, d.info.quick, std::move(scene)};
    }
    names.push_back(d.info.name);
  }
  const std::string near = nearestWord(name, names);
  throw InputError("stress: no case named '" + name + "'" +
                   (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

Scene transformedScene(const Scene& scene, double scale, const dvec3& offset) {
  Scene s = scene;
  const auto map = [&](const dvec3& p) { return p * scale + offset; };
  s.camera.eye = map(s.camera.eye);
  s.camera.target = map(s.camera.target);
  s.camera.near *= scale;
  s.camera.far *= scale;
  for (Light& l : s.lights) {
    l.center = map(l.center);
    l.radius *= scale;
    l.half_u *= scale;
    l.half_v *= scale;
  }
  for (SceneObject& o : s.objects) {
    o.mesh = placedMesh(o.mesh, dvec3(scale), offset);
    o.topology = analyzeTopology(o.mesh);
  }
  // The shadow maps' near plane is in world units; nothing else is.
  for (const char* id : {"hard-sm", "pcf", "accum", "flood04", "ssoc07"}) {
    nlohmann::json& p = s.parameters[id];
    if (!p.is_object()) p = nlohmann::json::object();
    const double near = p.contains("near") ? p["near"].get<double>() : 0.02;
    p["near"] = near * scale;
  }
  return s;
}

}  // namespace pipeline
