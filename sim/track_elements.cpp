#include "sim/track_elements.h"
#include "core/units.h"

#include <algorithm>
#include <cmath>

namespace ebba::sim {

namespace {

const double kDeg = deg2rad(1.0);

// An element's own frame: u along yaw, v to its left, z up, origin at (x, y, 0).
struct ElementFrame {
  Eigen::Vector2d origin;
  double yaw_deg;
  Eigen::Vector3d point(double u, double v, double z) const {
    const double c = std::cos(yaw_deg * kDeg), s = std::sin(yaw_deg * kDeg);
    return {origin.x() + c * u - s * v, origin.y() + s * u + c * v, z};
  }
  // Rotation of a box pitched by `pitch_deg` about the element's v axis (positive: nose down).
  Eigen::Matrix3d rotation(double pitch_deg = 0.0) const {
    return rotationZYX(yaw_deg, pitch_deg, 0.0);
  }
};

Color shade(Color c, double factor) {
  c.r = static_cast<float>(std::clamp(c.r * factor, 0.0, 1.0));
  c.g = static_cast<float>(std::clamp(c.g * factor, 0.0, 1.0));
  c.b = static_cast<float>(std::clamp(c.b * factor, 0.0, 1.0));
  return c;
}

// An axis-aligned (in the element frame) box spanning u0..u1, v0..v1, z0..z1.
TerrainBox span(const ElementFrame& f, double u0, double u1, double v0, double v1, double z0,
                double z1, const Color& color) {
  TerrainBox b;
  b.center = f.point(0.5 * (u0 + u1), 0.5 * (v0 + v1), 0.5 * (z0 + z1));
  b.size = {u1 - u0, v1 - v0, z1 - z0};
  b.rotation = f.rotation();
  b.color = color;
  return b;
}

// An incline whose top face runs from (u_low, 0) up to (u_high, h) (or down, if u_high < u_low),
// as a box pitched by the slope and thick enough to reach below the ground under its high end.
TerrainBox incline(const ElementFrame& f, double u_low, double u_high, double h, double width,
                   const Color& color) {
  const double run = std::fabs(u_high - u_low);
  const double a = std::atan2(h, run);             // slope angle
  const double dir = u_high > u_low ? 1.0 : -1.0;  // +1 ascending along u
  const double t = h * std::cos(a) + 0.05;         // solid down to 5 cm below ground
  // Top face centre, then back along the surface normal (pointing up and away from the high end).
  const double uc = 0.5 * (u_low + u_high), zc = 0.5 * h;
  const double nu = -dir * std::sin(a), nz = std::cos(a);
  TerrainBox b;
  b.center = f.point(uc - 0.5 * t * nu, 0.0, zc - 0.5 * t * nz);
  b.size = {std::hypot(run, h), width, t};
  b.rotation = f.rotation(-dir * a / kDeg);
  b.color = color;
  return b;
}

void ramp(const RampElement& r, const Color& c, std::vector<TerrainBox>& out) {
  const ElementFrame f{r.start, r.yaw_deg};
  const double h = r.topHeight();
  const double w = r.width;
  out.push_back(incline(f, 0.0, r.length, h, w, c));
  double u = r.length;
  if (r.plateau > 0.0) {
    out.push_back(span(f, u, u + r.plateau, -0.5 * w, 0.5 * w, 0.0, h, shade(c, 0.92)));
    u += r.plateau;
  }
  if (r.descent_angle_deg > 0.0) {
    const double run = h / std::tan(r.descent_angle_deg * kDeg);
    out.push_back(incline(f, u + run, u, h, w, shade(c, 0.85)));
  }
}

void stairs(const StairsElement& s, const Color& c, std::vector<TerrainBox>& out) {
  const ElementFrame f{s.start, s.yaw_deg};
  const double hw = 0.5 * s.width;
  // Each tread is a box solid down to the ground; the top tread is extended by `top`.
  for (int i = 0; i < s.count; ++i) {
    const double u0 = i * s.run;
    const double u1 = (i + 1) * s.run + (i == s.count - 1 ? s.top : 0.0);
    out.push_back(span(f, u0, u1, -hw, hw, 0.0, (i + 1) * s.rise, shade(c, i % 2 ? 0.9 : 1.0)));
  }
  if (!s.descend) return;
  const double u_top_end = s.count * s.run + s.top;
  for (int k = 1; k < s.count; ++k) {  // treads of height (count - k) * rise
    const double u0 = u_top_end + (k - 1) * s.run;
    out.push_back(span(f, u0, u0 + s.run, -hw, hw, 0.0, (s.count - k) * s.rise,
                       shade(c, (s.count - k - 1) % 2 ? 0.9 : 1.0)));
  }
}

void rails(const RailsElement& r, const Color& c, std::vector<TerrainBox>& out) {
  const ElementFrame f{r.start, r.yaw_deg};
  for (int i = 0; i < r.count; ++i) {
    if (r.orientation == RailOrientation::Across) {
      const double u0 = i * r.spacing;
      out.push_back(
          span(f, u0, u0 + r.rail_width, -0.5 * r.length, 0.5 * r.length, 0.0, r.height, c));
    } else {
      const double v = (i - 0.5 * (r.count - 1)) * r.spacing;
      out.push_back(
          span(f, 0.0, r.length, v - 0.5 * r.rail_width, v + 0.5 * r.rail_width, 0.0, r.height, c));
    }
  }
}

// Bricks on a plane through the field's lowest edge, tilted by incline_deg about the field's
// lateral axis; cells are laid out along that plane. Tilted bricks get an axis-aligned support
// below them so that no foot can slip under a brick.
void steppingField(const SteppingFieldElement& s, const Color& c, std::vector<TerrainBox>& out) {
  const ElementFrame f{s.center, s.yaw_deg};
  const double a = s.incline_deg * kDeg;
  const double p = s.cell_size + s.gap;
  const double len = s.nx * p - s.gap;  // along the incline
  const double wid = s.ny * p - s.gap;
  const double ur = -0.5 * len * std::cos(a);  // rear edge, horizontally centred field
  const double z_shift = -std::min(0.0, len * std::sin(a));
  auto bottomZ = [&](double along) { return s.base + z_shift + along * std::sin(a); };
  const std::vector<double> heights = s.cellHeights();
  for (int i = 0; i < s.nx; ++i) {
    for (int j = 0; j < s.ny; ++j) {
      const double h = heights[static_cast<size_t>(i) * s.ny + j];
      if (h < 1e-4) continue;
      const Color col = shade(c, (i + j) % 2 ? 0.88 : 1.0);
      const double v0 = -0.5 * wid + j * p, v1 = v0 + s.cell_size;
      const double s0 = i * p, s1 = s0 + s.cell_size;
      if (std::fabs(a) < 1e-9) {
        out.push_back(span(f, ur + s0, ur + s1, v0, v1, 0.0, s.base + h, col));
        continue;
      }
      const double sc = 0.5 * (s0 + s1);
      TerrainBox b;
      b.center = f.point(ur + sc * std::cos(a) - 0.5 * h * std::sin(a), 0.5 * (v0 + v1),
                         bottomZ(sc) + 0.5 * h * std::cos(a));
      b.size = {s.cell_size, s.cell_size, h};
      b.rotation = f.rotation(-s.incline_deg);
      b.color = col;
      out.push_back(b);
      // Support: fills up to half of the wedge under the brick's bottom face (never above its
      // top face).
      const double zb0 = bottomZ(s0), zb1 = bottomZ(s1);
      const double zs = std::min(zb0, zb1) + 0.5 * std::min(std::fabs(zb1 - zb0), h / std::cos(a));
      if (zs > 1e-4) {
        out.push_back(
            span(f, ur + s0 * std::cos(a), ur + s1 * std::cos(a), v0, v1, 0.0, zs, shade(c, 0.7)));
      }
    }
  }
}

}  // namespace

Eigen::Matrix3d rotationZYX(double yaw_deg, double pitch_deg, double roll_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Color elementColor(const TrackElement& e) {
  if (e.color) return *e.color;
  struct Visitor {
    Color operator()(const BoxElement&) const { return {0.66f, 0.62f, 0.56f, 1.0f}; }   // stone
    Color operator()(const RampElement&) const { return {0.78f, 0.62f, 0.42f, 1.0f}; }  // wood
    Color operator()(const StepElement&) const { return {0.55f, 0.66f, 0.78f, 1.0f}; }  // blue-grey
    Color operator()(const StairsElement&) const {
      return {0.85f, 0.74f, 0.55f, 1.0f};
    }  // sandstone
    Color operator()(const RailsElement&) const { return {0.42f, 0.42f, 0.48f, 1.0f}; }  // steel
    Color operator()(const SteppingFieldElement&) const {
      return {0.72f, 0.70f, 0.66f, 1.0f};  // cinder block
    }
    Color operator()(const HeightfieldElement& h) const {
      switch (h.kind) {
        case HeightfieldKind::Hill:
          return {0.46f, 0.64f, 0.36f, 1.0f};  // grass
        case HeightfieldKind::Gravel:
          return {0.62f, 0.60f, 0.57f, 1.0f};  // gravel
        default:
          return {0.58f, 0.47f, 0.35f, 1.0f};  // earth
      }
    }
  };
  return std::visit(Visitor{}, e.shape);
}

std::vector<TerrainBox> elementBoxes(const TrackElement& e) {
  std::vector<TerrainBox> out;
  const Color c = elementColor(e);
  if (const auto* b = std::get_if<BoxElement>(&e.shape)) {
    TerrainBox t;
    t.center = b->center;
    t.size = b->size;
    t.rotation = rotationZYX(b->yaw_deg, b->pitch_deg, b->roll_deg);
    t.color = c;
    out.push_back(t);
  } else if (const auto* r = std::get_if<RampElement>(&e.shape)) {
    ramp(*r, c, out);
  } else if (const auto* s = std::get_if<StepElement>(&e.shape)) {
    const ElementFrame f{s->start, s->yaw_deg};
    out.push_back(span(f, 0.0, s->length, -0.5 * s->width, 0.5 * s->width, 0.0, s->height, c));
  } else if (const auto* st = std::get_if<StairsElement>(&e.shape)) {
    stairs(*st, c, out);
  } else if (const auto* rl = std::get_if<RailsElement>(&e.shape)) {
    rails(*rl, c, out);
  } else if (const auto* sf = std::get_if<SteppingFieldElement>(&e.shape)) {
    steppingField(*sf, c, out);
  }
  return out;
}

}  // namespace ebba::sim
