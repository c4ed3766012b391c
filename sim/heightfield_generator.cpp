#include "sim/heightfield_generator.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::sim {

double uniform01(std::uint32_t draw) {
  return draw / 4294967296.0;
}

namespace {

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Local coordinates (u, v) of sample (ix, iy), origin at the field centre.
double sampleU(const HeightfieldElement& hf, int ix) {
  return -0.5 * hf.size.x() + ix * hf.dx();
}
double sampleV(const HeightfieldElement& hf, int iy) {
  return -0.5 * hf.size.y() + iy * hf.dy();
}

// A radially symmetric Gaussian hill of height `amplitude` and width `sigma`, shifted down so
// that it reaches zero on the circle inscribed in the field: no step at the field's border.
void hill(HeightfieldElement& hf) {
  const double r_edge = 0.5 * std::min(hf.size.x(), hf.size.y());
  const double g_edge = std::exp(-r_edge * r_edge / (2.0 * hf.sigma * hf.sigma));
  for (int iy = 0; iy < hf.ny; ++iy) {
    for (int ix = 0; ix < hf.nx; ++ix) {
      const double u = sampleU(hf, ix), v = sampleV(hf, iy);
      const double g = std::exp(-(u * u + v * v) / (2.0 * hf.sigma * hf.sigma));
      hf.heights[static_cast<size_t>(iy) * hf.nx + ix] =
          hf.amplitude * std::max(0.0, (g - g_edge) / (1.0 - g_edge));
    }
  }
}

// Value noise: random values in [0, 1] on a lattice of spacing feature_size, interpolated with
// smoothstep, scaled to [0, amplitude] and faded to zero within one feature size of the border.
void noise(HeightfieldElement& hf) {
  std::mt19937 rng(hf.seed);
  const double f = hf.feature_size;
  const int lx = static_cast<int>(std::ceil(hf.size.x() / f)) + 2;
  const int ly = static_cast<int>(std::ceil(hf.size.y() / f)) + 2;
  std::vector<double> lattice(static_cast<size_t>(lx) * ly);
  for (double& value : lattice) value = uniform01(rng());
  auto lat = [&](int i, int j) { return lattice[static_cast<size_t>(j) * lx + i]; };
  for (int iy = 0; iy < hf.ny; ++iy) {
    for (int ix = 0; ix < hf.nx; ++ix) {
      const double px = ix * hf.dx() / f, py = iy * hf.dy() / f;
      const int i = static_cast<int>(std::floor(px)), j = static_cast<int>(std::floor(py));
      const double tx = smoothstep(px - i), ty = smoothstep(py - j);
      const double a = lat(i, j) + (lat(i + 1, j) - lat(i, j)) * tx;
      const double b = lat(i, j + 1) + (lat(i + 1, j + 1) - lat(i, j + 1)) * tx;
      const double edge = std::min(
          {ix * hf.dx(), hf.size.x() - ix * hf.dx(), iy * hf.dy(), hf.size.y() - iy * hf.dy()});
      hf.heights[static_cast<size_t>(iy) * hf.nx + ix] =
          hf.amplitude * (a + (b - a) * ty) * smoothstep(edge / f);
    }
  }
}

// Gravel: rounded stones (ellipsoidal caps) of diameter ~feature_size and height up to
// amplitude at random positions, about 1.3 stones per feature_size^2 so that they overlap.
void gravel(HeightfieldElement& hf) {
  std::mt19937 rng(hf.seed);
  const double f = hf.feature_size;
  const int stones =
      std::max(1, static_cast<int>(std::ceil(1.3 * hf.size.x() * hf.size.y() / (f * f))));
  std::fill(hf.heights.begin(), hf.heights.end(), 0.0);
  for (int s = 0; s < stones; ++s) {
    const double cu = (uniform01(rng()) - 0.5) * hf.size.x();
    const double cv = (uniform01(rng()) - 0.5) * hf.size.y();
    const double r = 0.5 * f * (0.6 + 0.4 * uniform01(rng()));
    const double h = hf.amplitude * (0.5 + 0.5 * uniform01(rng()));
    const int ix0 =
        std::max(0, static_cast<int>(std::floor((cu - r + 0.5 * hf.size.x()) / hf.dx())));
    const int ix1 =
        std::min(hf.nx - 1, static_cast<int>(std::ceil((cu + r + 0.5 * hf.size.x()) / hf.dx())));
    const int iy0 =
        std::max(0, static_cast<int>(std::floor((cv - r + 0.5 * hf.size.y()) / hf.dy())));
    const int iy1 =
        std::min(hf.ny - 1, static_cast<int>(std::ceil((cv + r + 0.5 * hf.size.y()) / hf.dy())));
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double du = sampleU(hf, ix) - cu, dv = sampleV(hf, iy) - cv;
        const double q = 1.0 - (du * du + dv * dv) / (r * r);
        if (q <= 0.0) continue;
        double& z = hf.heights[static_cast<size_t>(iy) * hf.nx + ix];
        z = std::max(z, h * std::sqrt(q));
      }
    }
  }
}

}  // namespace

void readHeightCsv(const std::string& file, int& nx, int& ny, std::vector<double>& heights) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "cannot open heightfield file");
  heights.clear();
  nx = 0;
  ny = 0;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    std::stringstream ss(text);
    std::string cell;
    int count = 0;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      const std::string v = b == std::string::npos ? "" : cell.substr(b, e - b + 1);
      const auto h = parseDouble(v);  // locale-independent
      if (!h || !std::isfinite(*h)) {
        throw InputError(file, line_no,
                         "column " + std::to_string(count + 1) + ": '" + v + "' is not a number");
      }
      if (std::fabs(*h) > 100.0) {
        throw InputError(file, line_no,
                         "column " + std::to_string(count + 1) + ": height " + v +
                             " m is outside [-100, 100] m");
      }
      // The same bound as a generated heightfield (resources/tracks/README.md, "Limits").
      if (heights.size() >= 4000000) {
        throw InputError(file, line_no, "more than 4 million heights");
      }
      heights.push_back(*h);
      ++count;
    }
    if (ny == 0) nx = count;
    if (count != nx) {
      throw InputError(
          file, line_no,
          "row has " + std::to_string(count) + " values, the first " + std::to_string(nx));
    }
    ++ny;
  }
  if (nx < 2 || ny < 2) throw InputError(file, 0, "a height grid needs at least 2 x 2 values");
}

void generateHeightfield(HeightfieldElement& hf) {
  if (hf.kind == HeightfieldKind::File) {
    readHeightCsv(hf.file, hf.nx, hf.ny, hf.heights);
    return;
  }
  hf.nx = std::max(2, static_cast<int>(std::lround(hf.size.x() / hf.resolution)) + 1);
  hf.ny = std::max(2, static_cast<int>(std::lround(hf.size.y() / hf.resolution)) + 1);
  hf.heights.assign(static_cast<size_t>(hf.nx) * hf.ny, 0.0);
  switch (hf.kind) {
    case HeightfieldKind::Hill:
      hill(hf);
      break;
    case HeightfieldKind::Noise:
      noise(hf);
      break;
    case HeightfieldKind::Gravel:
      gravel(hf);
      break;
    case HeightfieldKind::File:
      break;
  }
}

}  // namespace ebba::sim
