// penumbra_demo: the main job until the command-line program of the
// scene/CLI issue exists. Renders shared/data/SCENE.md's bunny_plane through
// raster: A. depth prepass with per-vertex lit colour, B. z-pass two-sided
// stencil shadow volumes from the light centre, C. the shadowed pixels
// redrawn in ambient light (depth EQUAL, stencil != 0). Writes the image and
// the stencil buffer as PPM/PGM and prints every pass's counters.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "pipeline/bunny_plane.hpp"
#include "pipeline/netpbm_image.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"

namespace {

struct Options {
  std::string out_dir = "out";
  int size = 512;
  int threads = 0;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "penumbra_demo: %s (usage: penumbra_demo [--out DIR] [--size N] [--threads T])\n",
               problem.c_str());
  std::exit(2);
}

int parseInt(const std::string& flag, const char* value, int lo, int hi) {
  char* end = nullptr;
  const long v = std::strtol(value, &end, 10);
  if (end == value || *end != '\0' || v < lo || v > hi) {
    usage(flag + " expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
          "], got '" + value + "'");
  }
  return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage("missing value after " + a);
    if (a == "--out") {
      o.out_dir = argv[++i];
    } else if (a == "--size") {
      o.size = parseInt(a, argv[++i], 8, 8192);
    } else if (a == "--threads") {
      o.threads = parseInt(a, argv[++i], 0, 1024);
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  return o;
}

void report(const char* pass, const raster::DrawCounters& c) {
  std::printf(
      "%s: triangles %llu in, %llu set up; fragments %llu rasterized, %llu hi-z rejected, "
      "%llu early-depth rejected, %llu early-stencil rejected, %llu shaded, %llu written; "
      "tiles %llu, blocks %llu\n",
      pass, (unsigned long long)c.triangles_in, (unsigned long long)c.triangles_setup,
      (unsigned long long)c.fragments_rasterized, (unsigned long long)c.fragments_hiz,
      (unsigned long long)c.fragments_early_depth, (unsigned long long)c.fragments_early_stencil,
      (unsigned long long)c.fragments_shaded, (unsigned long long)c.fragments_written,
      (unsigned long long)c.tiles_touched, (unsigned long long)c.blocks_touched);
}

std::vector<shaders::ColoredVertex> colored(const pipeline::ClipMesh& m, float scale) {
  std::vector<shaders::ColoredVertex> v;
  for (size_t i = 0; i < m.clip.size(); ++i) {
    v.push_back({m.clip[i], glm::vec4(glm::vec3(m.color[i]) * scale, 1.0f)});
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  try {
    const pipeline::BunnyPlaneScene scene = pipeline::makeBunnyPlane(opt.size, opt.size);
    raster::Device device({.threads = opt.threads, .counters = true});
    raster::ColorSurface color(opt.size, opt.size);
    raster::DepthStencilSurface ds(opt.size, opt.size, raster::DepthFormat::D24_UNORM_S8_UINT);
    color.clear({0, 0, 0, 255});
    ds.clear(1.0f, 0);
    raster::Framebuffer fb;
    fb.color[0] = &color;
    fb.depth_stencil = &ds;

    // A. Depth prepass, lit.
    const raster::PipelineState a = pipeline::depthPrepassState(true);
    for (const pipeline::ClipMesh* m : {&scene.bunny, &scene.ground}) {
      const auto v = colored(*m, 1.0f);
      report("A depth prepass",
             device.draw(fb, a, std::span<const shaders::ColoredVertex>(v),
                         std::span<const uint32_t>(m->indices), shaders::ColoredVertexProgram{},
                         shaders::InterpolatedColor{}));
    }

    // B. z-pass shadow volumes: two-sided stencil, colour writes off.
    const raster::PipelineState b = pipeline::zpassShadowVolumeState(false);
    report("B shadow volumes",
           device.draw(fb, b, std::span<const glm::vec4>(scene.shadow_quads.clip),
                       std::span<const uint32_t>(scene.shadow_quads.indices),
                       shaders::ClipPositionVertex{}, raster::NullFragment{}));

    // C. Shadowed pixels in ambient light only.
    raster::PipelineState c;
    c.depth_stencil.depth_test = true;
    c.depth_stencil.depth_func = raster::CompareFunc::Equal;
    c.depth_stencil.stencil_test = true;
    c.depth_stencil.front.func = raster::CompareFunc::NotEqual;
    c.depth_stencil.back = c.depth_stencil.front;
    for (const pipeline::ClipMesh* m : {&scene.bunny, &scene.ground}) {
      const auto v = colored(*m, 0.3f);
      report("C shadowed",
             device.draw(fb, c, std::span<const shaders::ColoredVertex>(v),
                         std::span<const uint32_t>(m->indices), shaders::ColoredVertexProgram{},
                         shaders::InterpolatedColor{}));
    }

    std::filesystem::create_directories(opt.out_dir);
    std::vector<uint8_t> stencil_view(ds.stencil().begin(), ds.stencil().end());
    for (uint8_t& s : stencil_view)
      s = static_cast<uint8_t>(s == 0 ? 0 : 64 * std::min<int>(s, 3) + 63);
    pipeline::writePpmFromRgba(opt.out_dir + "/bunny_plane.ppm", opt.size, opt.size, color.bytes());
    pipeline::writePgm(opt.out_dir + "/bunny_stencil.pgm", opt.size, opt.size, stencil_view);
    std::printf("silhouette edges: %zu; wrote %s/bunny_plane.ppm and %s/bunny_stencil.pgm\n",
                scene.silhouette_edges, opt.out_dir.c_str(), opt.out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra_demo: %s\n", e.what());
    return 2;
  }
  return 0;
}
