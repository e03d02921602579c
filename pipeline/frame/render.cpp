#include "pipeline/frame/render.hpp"

#include "pipeline/frame/build_info.hpp"

#include <algorithm>
#include <optional>

#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"
#include "raster/device.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/lighting.hpp"

namespace pipeline {
namespace {

// A material texture as the GPUs of the time held it: RGBA8, row 0 at the top,
// each float converted by the device's own UNORM rule (precision.md §9).
std::unique_ptr<raster::ColorSurface> textureSurface(const ImageRGBA& image,
                                                     const raster::PrecisionModel& model) {
  auto s = std::make_unique<raster::ColorSurface>(image.width, image.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < 4; ++c) {
        s->row(y)[4 * x + c] = static_cast<uint8_t>(
            raster::unormFromFloat(image.rgba[(static_cast<size_t>(y) * image.width + x) * 4 + c],
                                   8, model.unorm_rounding));
      }
    }
  }
  return s;
}

const Technique& chooseTechnique(const Scene& scene, const std::string& id) {
  std::vector<std::string> ids;
  for (const auto& t : techniques())
    ids.push_back(t->info().id);
  for (const auto& [scene_id, params] : scene.parameters) {
    if (findTechnique(scene_id) == nullptr) {
      const std::string near = nearestWord(scene_id, ids);
      throw InputError(scene.path + ": techniques." + scene_id + ": unknown technique" +
                       (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    }
  }
  const Technique* t = findTechnique(id);
  if (t == nullptr) {
    const std::string near = nearestWord(id, ids);
    throw InputError("--technique " + id + ": unknown technique" +
                     (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                     "; `penumbra list` shows them");
  }
  return *t;
}

}  // namespace

RenderResult render(const Scene& scene, const RenderOptions& options) {
  const Technique& technique = chooseTechnique(scene, options.technique);
  const auto scene_params = scene.parameters.find(technique.info().id);
  const ParamValues params = resolveParams(
      technique.info(),
      scene_params == scene.parameters.end() ? nlohmann::json() : scene_params->second,
      options.overrides, scene.path, options.overrides_from);
  const int w = options.width > 0 ? options.width : scene.width;
  const int h = options.height > 0 ? options.height : scene.height;
  if (w > kMaxSceneSize || h > kMaxSceneSize) {
    throw InputError("--size " + std::to_string(w) + "x" + std::to_string(h) + ": at most " +
                     std::to_string(kMaxSceneSize) + " in each direction");
  }
  if (scene.lights.size() > static_cast<size_t>(shaders::kMaxLights)) {
    throw InputError(scene.path + ": lights: at most " + std::to_string(shaders::kMaxLights) +
                     " lights");
  }

  RenderResult result;
  result.technique = technique.info().id;
  result.params = params.all();
  result.width = w;
  result.height = h;
  const SceneGeometry geometry = buildSceneGeometry(scene, w, h);
  raster::Device device(
      {.threads = options.threads,
       .tile_size = options.tile_size > 0 ? options.tile_size : raster::kDefaultTileSize,
       .counters = true,
       .precision = options.precision,
       .trace = options.trace});
  result.threads = device.threads();
  result.precision_model = raster::describe(device.config().precision);
  PassLog log(options.dump_dir);
  log.on_begin = [&](const std::string& name) {
    if (options.trace != nullptr) {
      options.trace->setPass(name);
      options.trace->setLight(log.light());
    }
    if (options.on_pass) options.on_pass(name);
  };

  raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  ds.clear(1.0f, 0);
  result.lit = std::make_unique<raster::ColorSurface>(w, h, raster::ColorFormat::RGBA8_UNORM);
  result.lit->clearColor(glm::vec4(glm::vec3(scene.background), 1.0f));
  raster::Framebuffer depth_fb;
  depth_fb.depth_stencil = &ds;

  {
    PassScope prepass(log, "depth prepass");
    raster::BatchScope batch(device);
    drawDepthPrepass(device, depth_fb, geometry);
    log.add(batch.submit());
    prepass.end({{"depth", nullptr, &ds}});
  }

  for (size_t i = 0; i < scene.lights.size(); ++i) {
    auto v = std::make_unique<raster::ColorSurface>(w, h, raster::ColorFormat::R32F);
    v->clearColor(glm::vec4(1.0f));
    ds.clearStencil(0);
    std::unique_ptr<raster::ColorSurface> direct;
    VisibilityPass pass{scene, geometry, static_cast<int>(i), device, depth_fb, *v, params,
                        log,   &direct};
    log.setLight(static_cast<int>(i), scene.lights.size() > 1);
    technique.computeVisibility(pass);
    result.visibility.push_back(std::move(v));
    result.direct.push_back(std::move(direct));
  }
  log.setLight(-1, false);

  PassScope shading(log, "shading");
  std::vector<raster::Texture> v_textures;
  for (const auto& v : result.visibility)
    v_textures.push_back(raster::Texture::tex2D(*v));
  std::vector<std::optional<raster::Texture>> direct_textures;
  for (const auto& d : result.direct)
    direct_textures.push_back(d ? std::optional(raster::Texture::tex2D(*d)) : std::nullopt);
  raster::PipelineState shade;
  shade.depth_stencil.depth_test = true;
  shade.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer lit_fb;
  lit_fb.color[0] = result.lit.get();
  lit_fb.depth_stencil = &ds;
  std::vector<std::unique_ptr<raster::ColorSurface>> albedo_surfaces;
  std::vector<std::unique_ptr<raster::Texture>> albedo_textures;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& obj = scene.objects[o];
    shaders::BlinnPhong fs;
    fs.eye = glm::vec3(scene.camera.eye);
    fs.ambient = glm::vec3(scene.ambient);
    fs.diffuse = glm::vec3(obj.material.diffuse);
    fs.specular = glm::vec3(obj.material.specular);
    fs.shininess = obj.material.shininess;
    fs.light_count = static_cast<int>(scene.lights.size());
    for (size_t i = 0; i < scene.lights.size(); ++i) {
      fs.lights[i] = {glm::vec3(scene.lights[i].center),
                      glm::vec3(scene.lights[i].color * scene.lights[i].intensity)};
      if (obj.receives) fs.visibility[i] = &v_textures[i];
      if (obj.receives && direct_textures[i]) fs.direct[i] = &*direct_textures[i];
    }
    if (!obj.material.texture_path.empty()) {
      albedo_surfaces.push_back(textureSurface(obj.material.texture, device.config().precision));
      albedo_textures.push_back(
          std::make_unique<raster::Texture>(raster::Texture::tex2D(*albedo_surfaces.back())));
      fs.albedo = albedo_textures.back().get();
    }
    const auto& corners = geometry.objects[o].corners;
    device.labelDraws(obj.name);
    log.add(device.draw(lit_fb, shade, std::span<const shaders::LitVertex>(corners),
                        shaders::LitVertexProgram{}, fs));
  }
  device.labelDraws("");
  shading.end({{"lit", result.lit.get(), nullptr}});

  result.passes = log.passes();
  result.seconds = log.totalSeconds();
  result.buffers.push_back(
      {"depth_stencil", "D24_UNORM_S8_UINT", w, h, static_cast<size_t>(w) * h * (4 + 1)});
  for (size_t i = 0; i < result.visibility.size(); ++i) {
    result.buffers.push_back(
        {"V" + std::to_string(i), "R32F", w, h, static_cast<size_t>(w) * h * 4});
  }
  result.buffers.push_back({"lit", "RGBA8_UNORM", w, h, static_cast<size_t>(w) * h * 4});
  for (const BufferInfo& b : log.buffers())
    result.buffers.push_back(b);
  for (const auto& s : albedo_surfaces) {
    result.buffers.push_back({"texture", "RGBA8_UNORM", s->width(), s->height(),
                              static_cast<size_t>(s->width()) * s->height() * 4});
  }
  return result;
}

nlohmann::json renderStats(const Scene& scene, const RenderResult& r) {
  nlohmann::json j;
  j["penumbra"] = buildInfoJson();
  j["scene"] = scene.path;
  j["frame"] = scene.frame;
  j["technique"] = r.technique;
  const Technique* t = findTechnique(r.technique);
  if (t != nullptr) j["title"] = t->info().title;
  j["parameters"] = r.params;
  j["resolution"] = {r.width, r.height};
  j["threads"] = r.threads;
  j["precision_model"] = r.precision_model;
  j["triangles"] = scene.triangleCount();
  // Per light with an emission image: whether this technique's V follows it.
  nlohmann::json emission = nlohmann::json::array();
  for (const Light& l : scene.lights)
    emission.push_back(l.emission.empty()                    ? "none"
                       : t != nullptr && t->weighsEmission() ? "weighted"
                                                             : "ignored");
  j["light_emission"] = emission;
  // Whether this technique's V sees the scene's semi-opaque casters.
  // Per disk light: whether this technique samples the disk itself.
  nlohmann::json disks = nlohmann::json::array();
  for (const Light& l : scene.lights)
    disks.push_back(l.type != LightType::Disk                ? "not a disk"
                    : t != nullptr && t->samplesDiskLights() ? "sampled on the disk"
                                                             : "not sampled on the disk");
  j["disk_lights"] = disks;
  j["semi_opaque_casters"] = !scene.hasSemiOpaqueCaster()       ? "none"
                             : t != nullptr && t->sumsOpacity() ? "opacity summed"
                                                                : "ignored (drawn opaque)";
  j["total_seconds"] = r.seconds;
  nlohmann::json passes = nlohmann::json::array();
  for (const PassRecord& p : r.passes) {
    nlohmann::json counters = nlohmann::json::object();
    for (const auto& [name, value] : p.counters.fields())
      counters[name] = value;
    nlohmann::json pass = {
        {"name", p.name}, {"seconds", p.seconds}, {"draws", p.draws}, {"counters", counters}};
    if (p.light >= 0) pass["light"] = p.light;
    if (!p.technique_counters.empty()) {
      nlohmann::json own = nlohmann::json::object();
      for (const auto& [name, value] : p.technique_counters)
        own[name] = value;
      pass["technique_counters"] = own;
    }
    if (!p.notes.empty()) {
      nlohmann::json notes = nlohmann::json::object();
      for (const auto& [name, text] : p.notes)
        notes[name] = text;
      pass["notes"] = notes;
    }
    passes.push_back(pass);
  }
  j["passes"] = passes;
  nlohmann::json buffers = nlohmann::json::array();
  size_t total = 0;
  for (const BufferInfo& b : r.buffers) {
    buffers.push_back({{"name", b.name},
                       {"format", b.format},
                       {"width", b.width},
                       {"height", b.height},
                       {"bytes", b.bytes}});
    total += b.bytes;
  }
  j["buffers"] = buffers;
  j["buffer_bytes"] = total;
  return j;
}

}  // namespace pipeline
