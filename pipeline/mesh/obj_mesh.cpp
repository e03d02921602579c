#include "pipeline/mesh/obj_mesh.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pipeline {

TriangleMesh readObj(const std::string& path, std::vector<glm::dvec3>* exact_positions) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  TriangleMesh mesh;
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      glm::dvec3 p;
      if (!(s >> p.x >> p.y >> p.z)) fail("expected three coordinates after 'v'");
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        fail("non-finite vertex");
      mesh.positions.emplace_back(p);
      if (exact_positions != nullptr) exact_positions->push_back(p);
    } else if (tag == "f") {
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        std::string item;
        if (!(s >> item)) fail("expected a triangle (three indices) after 'f'");
        const long index = std::stol(item.substr(0, item.find('/')));
        if (index < 1) fail("index " + std::to_string(index) + " is not a 1-based vertex index");
        tri[k] = static_cast<uint32_t>(index - 1);
      }
      std::string extra;
      if (s >> extra) fail("only triangles are supported");
      mesh.triangles.push_back(tri);
    }
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (uint32_t v : mesh.triangles[i]) {
      if (v >= mesh.positions.size()) {
        throw std::runtime_error(path + ": triangle " + std::to_string(i) + " uses vertex " +
                                 std::to_string(v + 1) + " of " +
                                 std::to_string(mesh.positions.size()));
      }
    }
  }
  if (mesh.triangles.empty()) throw std::runtime_error(path + ": no triangles");
  return mesh;
}

}  // namespace pipeline
