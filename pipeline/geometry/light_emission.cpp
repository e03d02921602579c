#include "pipeline/geometry/light_emission.hpp"

#include <algorithm>
#include <string>

#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

// prefix from density: F at each column boundary, row by row.
void fillPrefix(shaders::EmissionGrid<double>& g) {
  g.prefix.assign(static_cast<size_t>(g.rows) * (g.columns + 1), 0.0);
  for (int j = 0; j < g.rows; ++j) {
    double* row = &g.prefix[static_cast<size_t>(j) * (g.columns + 1)];
    for (int i = 0; i < g.columns; ++i)
      row[i + 1] = row[i] + g.cell(i, j) * (g.xs[i + 1] - g.xs[i]);
  }
}

std::vector<double> uniformBounds(int cells) {
  std::vector<double> b(cells + 1);
  for (int i = 0; i <= cells; ++i)
    b[i] = (2.0 * i - cells) / cells;
  return b;
}

// The boundaries of `bounds` strictly inside (lo, hi), with lo and hi.
std::vector<double> boundsWithin(const std::vector<double>& bounds, double lo, double hi) {
  std::vector<double> out{lo};
  for (double b : bounds)
    if (b > lo && b < hi) out.push_back(b);
  out.push_back(hi);
  return out;
}

}  // namespace

bool hasEmission(const Light& light) {
  return light.type == LightType::Rect && !light.emission.empty();
}

double emissionLuminance(const ImageRGBA& image, int x, int y) {
  const float* t = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
  return 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2];
}

double emissionWeight(const Light& light, const ImageRGBA& image, int x, int y) {
  if (light.emission_channel < 0) return emissionLuminance(image, x, y);
  return image.rgba[(static_cast<size_t>(y) * image.width + x) * 4 + light.emission_channel];
}

shaders::EmissionGrid<double> emissionGrid(const Light& light) {
  const ImageRGBA& image = light.emissionImage();
  shaders::EmissionGrid<double> g;
  g.columns = image.width;
  g.rows = image.height;
  g.xs = uniformBounds(g.columns);
  g.ys = uniformBounds(g.rows);
  g.density.resize(static_cast<size_t>(g.columns) * g.rows);
  double total = 0.0;
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.columns; ++i) {
      const double y = emissionWeight(light, image, i, g.rows - 1 - j);  // the top is t = 1
      g.density[static_cast<size_t>(j) * g.columns + i] = y;
      total += y;
    }
  }
  if (!(total > 0.0))
    throw InputError(image.path + ": the emission is black everywhere (the light emits nothing)");
  // Each cell's area is 4 / (columns rows): density = y columns rows / (4 total).
  const double scale = static_cast<double>(g.columns) * g.rows / (4.0 * total);
  for (double& d : g.density)
    d *= scale;
  fillPrefix(g);
  return g;
}

double emissionDensity(const shaders::EmissionGrid<double>& g, const glm::dvec2& st) {
  return g.cell(shaders::startCell(g.xs, st.x, 1.0), shaders::startCell(g.ys, st.y, 1.0));
}

std::vector<double> emissionSampleWeights(const Light& light, const std::vector<glm::dvec2>& unit) {
  if (!hasEmission(light)) return {};
  const shaders::EmissionGrid<double> grid = emissionGrid(light);
  std::vector<double> w;
  double total = 0.0;
  for (const glm::dvec2& u : unit) {
    w.push_back(emissionDensity(grid, 2.0 * u - 1.0));
    total += w.back();
  }
  if (!(total > 0.0))
    throw InputError(light.emissionImage().path + ": none of the " + std::to_string(unit.size()) +
                     " light samples lies on an emitting texel; use more samples");
  for (double& x : w)
    x /= total;
  return w;
}

shaders::EmissionGrid<double> emissionSubGrid(const shaders::EmissionGrid<double>& g, double s0,
                                              double s1, double t0, double t1, double& share) {
  const std::vector<double> xs = boundsWithin(g.xs, s0, s1), ys = boundsWithin(g.ys, t0, t1);
  shaders::EmissionGrid<double> sub;
  sub.columns = static_cast<int>(xs.size()) - 1;
  sub.rows = static_cast<int>(ys.size()) - 1;
  auto local = [](const std::vector<double>& b) {
    std::vector<double> out(b.size());
    const double lo = b.front(), hi = b.back();
    for (size_t k = 0; k < b.size(); ++k)
      out[k] = k == 0 ? -1.0 : k + 1 == b.size() ? 1.0 : -1.0 + 2.0 * (b[k] - lo) / (hi - lo);
    return out;
  };
  sub.xs = local(xs);
  sub.ys = local(ys);
  sub.density.resize(static_cast<size_t>(sub.columns) * sub.rows);
  share = 0.0;
  for (int j = 0; j < sub.rows; ++j) {
    for (int i = 0; i < sub.columns; ++i) {
      const double d = emissionDensity(g, {0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])});
      sub.density[static_cast<size_t>(j) * sub.columns + i] = d;
      share += d * (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
    }
  }
  // In the part's own coordinates ds dt = (s1 - s0)(t1 - t0) / 4 dsigma dtau.
  const double scale = share > 0.0 ? (s1 - s0) * (t1 - t0) / (4.0 * share) : 0.0;
  for (double& d : sub.density)
    d = share > 0.0 ? d * scale : 0.25;
  fillPrefix(sub);
  return sub;
}

shaders::EmissionGrid<float> toFloat(const shaders::EmissionGrid<double>& g) {
  shaders::EmissionGrid<float> f;
  f.columns = g.columns;
  f.rows = g.rows;
  auto narrow = [](const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); };
  f.xs = narrow(g.xs);
  f.ys = narrow(g.ys);
  f.density = narrow(g.density);
  f.prefix = narrow(g.prefix);
  return f;
}

}  // namespace pipeline
