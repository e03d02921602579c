// penumbra_make_scenes: builds the shipped meshes (data/meshes/*.drc) and
// scene files (data/scenes/*.json) from the sources in data/sources and the
// procedural builders, deterministically: running it again gives the same
// bytes (a test checks the committed files against a fresh run).
//   penumbra_make_scenes SOURCES_DIR OUT_DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/common.hpp>
#include <nlohmann/json.hpp>

#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/mesh/obj_mesh.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"

namespace {

using nlohmann::json;
using pipeline::TriangleMesh;

json vec(double x, double y, double z) {
  return json::array({x, y, z});
}

// The SCENE.md camera and light, shared by most scenes.
json defaultCamera() {
  return {{"eye", vec(0, 1.5, 3.5)},
          {"target", vec(0, 0.4, 0)},
          {"up", vec(0, 1, 0)},
          {"fov_y", 45.0},
          {"near", 0.1},
          {"far", 100.0}};
}
json sphereLight(double radius = 0.3) {
  return {{"type", "sphere"},
          {"center", vec(1.5, 3.0, 1.0)},
          {"radius", radius},
          {"color", vec(1, 1, 1)},
          {"intensity", 1.0}};
}
json ground() {
  return {{"name", "ground"},
          {"mesh", "../meshes/plane.drc"},
          {"material", {{"diffuse", vec(0.6, 0.65, 0.7)}}},
          {"casts", false},
          {"receives", true}};
}
json object(const std::string& name, const std::string& mesh, json transform, json diffuse,
            bool casts = true, bool receives = true) {
  return {{"name", name},
          {"mesh", "../meshes/" + mesh + ".drc"},
          {"transform", std::move(transform)},
          {"material",
           {{"diffuse", std::move(diffuse)}, {"specular", vec(0.3, 0.3, 0.3)}, {"shininess", 32}}},
          {"casts", casts},
          {"receives", receives}};
}
json scene(const std::string& name, const std::string& description, json objects,
           json light = sphereLight()) {
  return {{"name", name},
          {"description", description},
          {"resolution", {512, 512}},
          {"camera", defaultCamera()},
          {"ambient", vec(0.15, 0.15, 0.15)},
          {"background", vec(0.0, 0.0, 0.0)},
          {"lights", json::array({std::move(light)})},
          {"objects", std::move(objects)}};
}

// dump(2), with arrays of numbers kept on one line ("[0.0, 1.5, 3.5]").
std::string format(const json& j) {
  const std::string pretty = j.dump(2);
  std::string out;
  for (size_t i = 0; i < pretty.size(); ++i) {
    if (pretty[i] == '[') {
      const size_t close = pretty.find(']', i);
      const std::string inner = pretty.substr(i + 1, close - i - 1);
      if (inner.find_first_not_of("0123456789.eE+-, \n") == std::string::npos) {
        std::string flat;
        bool space = false;
        for (char c : inner) {
          if (c == ' ' || c == '\n') {
            space = !flat.empty();
            continue;
          }
          if (space && flat.back() == ',') flat += ' ';
          space = false;
          flat += c;
        }
        out += "[" + flat + "]";
        i = close;
        continue;
      }
    }
    out += pretty[i];
  }
  return out;
}

void writeJson(const std::string& path, const json& j) {
  const std::string text = format(j) + "\n";
  pipeline::writeFileAtomically(path, std::span<const char>(text.data(), text.size()));
}

// The meshes: the bunny as SCENE.md's bunny_plane defines it, the plane and
// the welded teapot from their sources, and the procedural shapes.
void writeMeshes(const std::string& sources, const std::string& out) {
  auto mesh = [&](const std::string& name, const TriangleMesh& m) {
    pipeline::writeDracoMesh(out + "/meshes/" + name + ".drc", m);
  };
  // The bunny as SCENE.md's bunny_plane defines it: scaled to height 1 and
  // centred on its bbox, computed in double from the file's decimals,
  // rounded once to float.
  std::vector<glm::dvec3> exact;
  TriangleMesh bunny = pipeline::readObj(sources + "/bunny.obj", &exact);
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::dvec3& p : exact) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double s = 1.0 / (hi.y - lo.y);
  const glm::dvec3 t(-s * (lo.x + hi.x) / 2.0, -s * lo.y, -s * (lo.z + hi.z) / 2.0);
  for (size_t i = 0; i < exact.size(); ++i)
    bunny.positions[i] = glm::vec3(s * exact[i] + t);
  mesh("bunny", bunny);
  mesh("plane", pipeline::readObj(sources + "/plane.obj"));
  mesh("teapot", pipeline::weldExact(pipeline::readObj(sources + "/teapot.obj")));
  mesh("cylinder", pipeline::makeCylinder(1.0, 1.0, 48));
  mesh("sphere", pipeline::makeIcosphere(3));
  mesh("box", pipeline::makeBox(1.0, 1.0, 1.0));
  mesh("torus", pipeline::makeTorus(1.0, 0.3, 64, 24));
  mesh("acute", pipeline::makeAcutePrism(8.0, 1.0, 0.02));
  mesh("terrain", pipeline::makeTerrain(224, 10.0, 0.35, 6, 20021));
}

// The bunny scene and the scenes of simple shapes over the ground.
void writeShapeScenes(const std::string& out) {
  json def = scene("default",
                   "SCENE.md bunny_plane: the Stanford bunny (height 1) on a 10x10 ground, "
                   "spherical light of radius 0.3",
                   json::array({{{"name", "bunny"},
                                 {"mesh", "../meshes/bunny.drc"},
                                 {"material",
                                  {{"diffuse", vec(0.9, 0.85, 0.8)},
                                   {"specular", vec(0.3, 0.3, 0.3)},
                                   {"shininess", 32}}},
                                 {"casts", true},
                                 {"receives", true}},
                                ground()}));
  writeJson(out + "/scenes/default.json", def);
  // A disk light turned 28 degrees from facing straight down, towards the bunny:
  // its fixed ellipse of samples, not a sphere's disk turned to each point.
  const json disk_light = {
      {"type", "disk"}, {"center", vec(1.5, 3.0, 1.0)}, {"normal", vec(-0.45, -1.0, -0.3)},
      {"radius", 0.4},  {"color", vec(1, 1, 1)},        {"intensity", 1.0}};
  writeJson(out + "/scenes/disk.json",
            scene("disk",
                  "the bunny under a tilted planar disk light (radius 0.4): penumbrae of a "
                  "fixed disk, wider across its tilt than along it",
                  def["objects"], disk_light));

  writeJson(
      out + "/scenes/cylinder.json",
      scene("cylinder",
            "a capped cylinder floating over a plane: straight silhouette edges, a "
            "long umbra and two penumbra flanks",
            json::array({object("cylinder", "cylinder",
                                {{"scale", vec(0.25, 0.8, 0.25)}, {"translate", vec(0, 0.3, 0)}},
                                vec(0.8, 0.3, 0.3)),
                         ground()})));
  const json spheres_plate_objects = json::array(
      {object("sphere_a", "sphere", {{"scale", 0.2}, {"translate", vec(-0.6, 0.45, 0.2)}},
              vec(0.3, 0.7, 0.3)),
       object("sphere_b", "sphere", {{"scale", 0.15}, {"translate", vec(0.0, 0.8, -0.2)}},
              vec(0.3, 0.3, 0.8)),
       object("sphere_c", "sphere", {{"scale", 0.25}, {"translate", vec(0.6, 0.35, 0.0)}},
              vec(0.8, 0.6, 0.2)),
       object("plate", "box",
              {{"scale", vec(0.35, 0.01, 0.35)},
               {"rotate", {{"axis", vec(0, 1, 0)}, {"degrees", 30.0}}},
               {"translate", vec(0.0, 1.1, 0.3)}},
              vec(0.7, 0.7, 0.7)),
       ground()});
  writeJson(out + "/scenes/spheres_plate.json",
            scene("spheres_plate",
                  "three spheres and a thin flat plate casting onto a plane: curved "
                  "silhouettes, and a caster thinner than the penumbra it makes",
                  spheres_plate_objects));
  // Three semi-opaque casters whose shadows overlap in pairs, opacities
  // whole quarters (dcs08's default 4 levels hold them exactly): the veil
  // (0.25) over the sphere (0.5) sums to 0.75; the sphere's shadow falls
  // half on the box (0.75) and past it on the ground, where 1.25 saturates.
  json translucent = json::array(
      {object("glass_sphere", "sphere", {{"scale", 0.22}, {"translate", vec(-0.1, 0.75, 0.1)}},
              vec(0.5, 0.7, 0.9)),
       object("smoke_box", "box",
              {{"scale", vec(0.2, 0.2, 0.2)}, {"translate", vec(-0.45, 0.2, -0.35)}},
              vec(0.7, 0.5, 0.4)),
       object("veil", "box",
              {{"scale", vec(0.2, 0.01, 0.3)},
               {"rotate", {{"axis", vec(0, 1, 0)}, {"degrees", 20.0}}},
               {"translate", vec(-0.07, 1.15, 0.17)}},
              vec(0.8, 0.8, 0.8)),
       ground()});
  translucent[0]["opacity"] = 0.5;
  translucent[1]["opacity"] = 0.75;
  translucent[2]["opacity"] = 0.25;
  writeJson(out + "/scenes/translucent.json",
            scene("translucent",
                  "three semi-opaque casters (opacity 0.5, 0.75 and 0.25) whose shadows "
                  "overlap: dcs08 sums their opacity per light sample, saturating at 1",
                  translucent));
  writeJson(out + "/scenes/torus.json",
            scene("torus",
                  "a torus over a plane: a lit hole inside the umbra, where penumbrae "
                  "from opposite silhouettes meet",
                  json::array(
                      {object("torus", "torus", {{"scale", 0.4}, {"translate", vec(0.0, 0.5, 0.0)}},
                              vec(0.8, 0.6, 0.2)),
                       ground()})));
  json plates = json::array();
  for (int k = 0; k < 9; ++k) {  // each turned 10 degrees further, so the edges differ
    plates.push_back(object("plate" + std::to_string(k), "box",
                            {{"scale", vec(0.3, 0.01, 0.3)},
                             {"rotate", {{"axis", vec(0, 1, 0)}, {"degrees", 10.0 * k}}},
                             {"translate", vec(0.0, 0.5 + 0.07 * k, 0.0)}},
                            vec(0.5 + 0.05 * k, 0.5, 0.7 - 0.05 * k)));
  }
  plates.push_back(ground());
  writeJson(out + "/scenes/stacked.json",
            scene("stacked",
                  "nine thin plates stacked under the light: a hard depth complexity of "
                  "nine, past what dcs08's base-8 counters hold (7)",
                  plates));
  // The 2004 flood-fill paper's Figure 3: a lit ball that the camera sees in
  // front of the ground where a plate's hard shadow falls. The ground pixels
  // beside the ball's outline are inner pixels with lit neighbours, but
  // their occluding texels lie inside the plate, not on its silhouette.
  writeJson(
      out + "/scenes/false_boundary.json",
      scene("false_boundary",
            "a lit ball seen in front of a plate's hard shadow on the ground: inner "
            "pixels beside lit ones that are no shadow boundary (flood04's boundary "
            "verification, the 2004 paper's Figure 3)",
            json::array(
                {object("plate", "box",
                        {{"scale", vec(0.3, 0.01, 0.3)}, {"translate", vec(0.5, 1.0, -0.067)}},
                        vec(0.7, 0.7, 0.7)),
                 object("ball", "sphere", {{"scale", 0.25}, {"translate", vec(0.0, 0.25, 0.3)}},
                        vec(0.8, 0.2, 0.2)),
                 ground()})));
  // A light wider than the casters: single-sample-point techniques
  // (wedge02's and flood04's one silhouette from the centre) misjudge the
  // penumbra most where the light is large against the occluder.
  writeJson(out + "/scenes/wide_light.json",
            scene("wide_light",
                  "three spheres and a plate under a sphere light of radius 0.8, wider than "
                  "each caster: the single-sample-point artifact at its largest",
                  spheres_plate_objects, sphereLight(0.8)));
  writeJson(out + "/scenes/acute.json",
            scene("acute",
                  "a thin triangle with an 8 degree apex: wedges around an acute "
                  "silhouette vertex",
                  json::array({object("acute", "acute",
                                      {{"rotate", {{"axis", vec(0, 1, 0)}, {"degrees", 200.0}}},
                                       {"translate", vec(0.4, 0.4, 0.2)}},
                                      vec(0.8, 0.8, 0.8)),
                               ground()})));
}

// The 2007 occlusion-camera paper's failure cases (its section 6) that no
// other scene shows.
void writeOcclusionCameraScenes(const std::string& out) {
  // Small concavities (a fork's tines, gaps narrower than the penumbrae) and
  // heavily overlapping distortion regions (a grille under a wide light).
  json fork = json::array({object(
      "handle", "box", {{"scale", vec(0.36, 0.015, 0.4)}, {"translate", vec(0.0, 0.6, 0.5)}},
      vec(0.75, 0.75, 0.8))});
  for (int k = 0; k < 4; ++k) {
    fork.push_back(object(
        "tine" + std::to_string(k), "box",
        {{"scale", vec(0.03, 0.015, 0.45)}, {"translate", vec(-0.135 + 0.09 * k, 0.6, 0.075)}},
        vec(0.75, 0.75, 0.8)));
  }
  fork.push_back(ground());
  writeJson(out + "/scenes/fork.json",
            scene("fork",
                  "a fork's four tines and handle over the ground: concavities 0.06 wide "
                  "under penumbrae about 0.1 wide, where several penumbrae meet in a small "
                  "region (the 2007 occlusion-camera paper's Figure 12)",
                  fork));
  json grille = json::array();
  for (int k = 0; k < 7; ++k) {
    const double c = -0.36 + 0.12 * k;
    grille.push_back(object("bar_x" + std::to_string(k), "box",
                            {{"scale", vec(0.8, 0.02, 0.02)}, {"translate", vec(0.0, 0.8, c)}},
                            vec(0.6, 0.5, 0.4)));
    grille.push_back(object("bar_z" + std::to_string(k), "box",
                            {{"scale", vec(0.02, 0.02, 0.8)}, {"translate", vec(c, 0.82, 0.0)}},
                            vec(0.4, 0.5, 0.6)));
  }
  grille.push_back(ground());
  writeJson(out + "/scenes/grille.json",
            scene("grille",
                  "a grille of 14 thin bars under a sphere light of radius 0.5: every "
                  "ground point lies in several bars' penumbrae, the distortion regions "
                  "overlap heavily",
                  grille, sphereLight(0.5)));
}

// Scenes of many or large receivers: teapots, landscape.
void writeReceiverScenes(const std::string& out) {
  json teapots = json::array();
  const double tp_pos[4][2] = {{-0.7, -0.3}, {0.7, -0.3}, {-0.4, 0.6}, {0.5, 0.6}};
  for (int i = 0; i < 4; ++i) {
    json t = object("teapot" + std::to_string(i), "teapot",
                    {{"scale", 0.03},
                     {"rotate", {{"axis", vec(0, 1, 0)}, {"degrees", 40.0 * i}}},
                     {"translate", vec(tp_pos[i][0], 0.236, tp_pos[i][1])}},
                    vec(0.75, 0.75, 0.8), false, true);
    teapots.push_back(t);
  }
  teapots.push_back(object("caster", "sphere", {{"scale", 0.18}, {"translate", vec(0.2, 1.2, 0.2)}},
                           vec(0.8, 0.3, 0.3)));
  teapots.push_back(ground());
  writeJson(out + "/scenes/teapots.json",
            scene("teapots",
                  "a complex receiver: four Utah teapots (open meshes, receivers only) "
                  "under a sphere, shadows falling across curved, self-occluding surfaces",
                  teapots));
  writeJson(out + "/scenes/landscape.json",
            scene("landscape",
                  "a 100k-triangle fractal terrain as receiver under the bunny: many "
                  "receiver triangles, and penumbrae over steep slopes",
                  json::array(
                      {object("bunny", "bunny", {{"scale", 0.8}, {"translate", vec(0.0, 0.6, 0.0)}},
                              vec(0.9, 0.85, 0.8)),
                       {{"name", "terrain"},
                        {"mesh", "../meshes/terrain.drc"},
                        {"material", {{"diffuse", vec(0.55, 0.6, 0.45)}}},
                        {"casts", false},
                        {"receives", true}}})));
}

// An animated light: four frames of a bright band four texels wide that
// moves across the rectangle (columns 4k to 4k + 3 of 16 at 255, the rest
// at 24), so each frame's penumbrae lean another way.
void writeAnimatedScene(const std::string& out, const json& objects, const json& rect_light) {
  json sequence = json::array();
  for (int k = 0; k < 4; ++k) {
    pipeline::Image8 band{16, 16, 1, std::vector<uint8_t>(16 * 16, 24)};
    for (int y = 0; y < 16; ++y)
      for (int x = 4 * k; x < 4 * k + 4; ++x)
        band.pixels[y * 16 + x] = 255;
    const std::string name = "animated_emission_" + std::to_string(k) + ".png";
    pipeline::writePng(std::string(out).append("/scenes/").append(name), band);
    sequence.push_back(name);
  }
  json light = rect_light;
  light["emission"] = sequence;
  json animated = scene("animated",
                        "overlap's casters under an animated rect light: a bright band that "
                        "crosses the light in four frames (\"frame\" or --frame picks one)",
                        objects, light);
  animated["frame"] = 0;
  writeJson(out + "/scenes/animated.json", animated);
}

// The rect-light scenes: overlap, and the same casters under a textured
// light (by luminance and per RGB channel).
void writeRectLightScenes(const std::string& out) {
  const json overlap_objects =
      json::array({object("upper", "sphere", {{"scale", 0.2}, {"translate", vec(0.45, 1.2, 0.3)}},
                          vec(0.3, 0.7, 0.3)),
                   object("lower", "box",
                          {{"scale", vec(0.25, 0.15, 0.25)}, {"translate", vec(0.05, 0.5, 0.05)}},
                          vec(0.3, 0.3, 0.8)),
                   ground()});
  const json rect_light = {{"type", "rect"},
                           {"center", vec(1.5, 3.0, 1.0)},
                           {"half_u", vec(0.3, 0.0, 0.0)},
                           {"half_v", vec(0.0, 0.0, 0.3)},
                           {"color", vec(1, 1, 1)},
                           {"intensity", 1.0}};
  writeJson(out + "/scenes/overlap.json",
            scene("overlap",
                  "two casters overlapping as seen from the light: penumbrae that add up "
                  "where the occluders' shadows overlap",
                  overlap_objects, rect_light));
  // Two strip lights on one rectangle (16 x 16 texels): a bright warm
  // strip over columns 0-4, nothing over 5-10, a dim cool strip over
  // 11-15 that is brighter in its top half (t > 0), so that s, t and the
  // dark middle are all visible in the penumbrae.
  pipeline::Image8 strips{16, 16, 3, std::vector<uint8_t>(16 * 16 * 3, 0)};
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      uint8_t* t = &strips.pixels[(y * 16 + x) * 3];
      if (x <= 4) {
        t[0] = 255, t[1] = 230, t[2] = 200;
      } else if (x >= 11) {
        const int level = y < 8 ? 128 : 48;
        t[0] = static_cast<uint8_t>(level * 3 / 4), t[1] = static_cast<uint8_t>(level * 7 / 8),
        t[2] = static_cast<uint8_t>(level);
      }
    }
  }
  pipeline::writePng(out + "/scenes/textured_emission.png", strips);
  json textured_light = rect_light;
  textured_light["emission"] = "textured_emission.png";
  writeJson(out + "/scenes/textured.json",
            scene("textured",
                  "overlap's casters under a textured rect light (two strips of unequal "
                  "brightness, dark between): penumbrae weighted by the emission",
                  overlap_objects, textured_light));
  textured_light["emission_channels"] = "rgb";
  writeJson(out + "/scenes/textured_rgb.json",
            scene("textured_rgb",
                  "textured's light weighed per colour channel: three lights, one per "
                  "channel (the warm strip reddens, the cool strip blues the penumbrae)",
                  overlap_objects, textured_light));
  writeAnimatedScene(out, overlap_objects, rect_light);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: penumbra_make_scenes SOURCES_DIR OUT_DIR\n");
    return 2;
  }
  const std::string sources = argv[1], out = argv[2];
  try {
    std::filesystem::create_directories(out + "/meshes");
    std::filesystem::create_directories(out + "/scenes");
    writeMeshes(sources, out);
    writeShapeScenes(out);
    writeOcclusionCameraScenes(out);
    writeReceiverScenes(out);
    writeRectLightScenes(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra_make_scenes: %s\n", e.what());
    return 1;
  }
  return 0;
}
