// penumbra demo: the main job. Renders data/scenes/default.json with every
// technique that exists, writes each one's lit image, V and stats under
// OUT/<technique>/, a contact sheet (top row the lit images, bottom row the V
// heat maps, in the order of `penumbra list`, each column and row labelled
// on the image) and a table of time per
// technique (printed, and OUT/times.md).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/frame/render.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/io/sheet_labels.hpp"
#include "pipeline/scene/data_dir.hpp"

namespace cli {

int runDemo(const CommonOptions& options) {
  const pipeline::Scene scene = pipeline::loadScene(pipeline::sceneDirectory() + "/default.json");
  pipeline::RenderOptions ro;
  ro.threads = options.threads;
  if (!options.size.empty()) std::tie(ro.width, ro.height) = parseSize(options.size);

  const auto& all = pipeline::techniques();
  std::vector<pipeline::Image8> lit, heat;
  std::ostringstream table;
  table << "| technique | total ms | passes (ms) |\n|---|---:|---|\n";
  Progress progress("demo", static_cast<int>(all.size()), options.quiet);
  std::filesystem::create_directories(options.out_dir);
  for (const auto& t : all) {
    const std::string id = t->info().id;
    progress.step(id);
    ro.technique = id;
    const pipeline::RenderResult r = pipeline::render(scene, ro);
    const std::string dir = options.out_dir + "/" + id;
    std::filesystem::create_directories(dir);
    lit.push_back(pipeline::surfaceBytes(*r.lit));
    const pipeline::ImageF v = pipeline::surfaceValues(*r.visibility[0]);
    heat.push_back(pipeline::heatMap(v, 0, 0.0f, 1.0f));
    pipeline::writePng(dir + "/lit.png", lit.back());
    pipeline::writeExr(dir + "/V.exr", v);
    const std::string stats = pipeline::renderStats(scene, r).dump(2) + "\n";
    pipeline::writeFileAtomically(dir + "/stats.json",
                                  std::span<const char>(stats.data(), stats.size()));
    char line[64];
    std::snprintf(line, sizeof line, "| %s | %.1f | ", id.c_str(), r.seconds * 1e3);
    table << line;
    for (size_t p = 0; p < r.passes.size(); ++p) {
      std::snprintf(line, sizeof line, "%s%s %.1f", p ? ", " : "", r.passes[p].name.c_str(),
                    r.passes[p].seconds * 1e3);
      table << line;
    }
    table << " |\n";
  }
  progress.done();
  std::vector<pipeline::Image8> sheet = lit;
  sheet.insert(sheet.end(), heat.begin(), heat.end());
  pipeline::SheetLabels labels;
  for (const auto& t : all)
    labels.columns.push_back(t->info().id);
  labels.rows = {"lit", "V\n0 black\n1 white"};
  const int columns = static_cast<int>(lit.size());
  std::optional<pipeline::Image8> labeled = pipeline::labeledContactSheet(sheet, columns, labels);
  if (!labeled) {
    std::fprintf(stderr,
                 "penumbra demo: cannot load the label font %s (Debian: fonts-dejavu-core); "
                 "contact_sheet.png has no labels\n",
                 pipeline::kLabelFont);
  }
  pipeline::writePng(options.out_dir + "/contact_sheet.png",
                     labeled ? *labeled : pipeline::contactSheet(sheet, columns));
  std::ostringstream legend;
  legend << "contact_sheet.png: columns";
  for (const auto& t : all)
    legend << " " << t->info().id;
  legend << "; top row lit image, bottom row V (heat map, black 0 .. white 1)\n";
  const std::string text =
      "# penumbra demo: " + scene.path + "\n\n" + legend.str() + "\n" + table.str();
  pipeline::writeFileAtomically(options.out_dir + "/times.md",
                                std::span<const char>(text.data(), text.size()));
  if (!options.quiet) {
    std::fputs(table.str().c_str(), stdout);
    std::printf("%swrote %s/contact_sheet.png and %s/times.md\n", legend.str().c_str(),
                options.out_dir.c_str(), options.out_dir.c_str());
  }
  return 0;
}

}  // namespace cli
