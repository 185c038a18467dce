#include "geometry/lees_edwards_box.hpp"

#include <cmath>

namespace stribeck {

namespace {
// Brings v into [-L/2, L/2]; floor-based so that any number of periods is removed in one step.
double nearest_periodic(double v, double L) { return v - L * std::floor(v / L + 0.5); }
double into_cell(double v, double L) {
  double w = v - L * std::floor(v / L);
  return w >= L ? 0.0 : w;  // floor can round up to exactly L for tiny negative v
}
}  // namespace

void LeesEdwardsBox::set_offset(double delta) { offset_ = into_cell(delta, L_.x()); }

MinimumImage LeesEdwardsBox::separation(const Vec3& xi, const Vec3& xj) const {
  MinimumImage m;
  m.d = xj - xi;
  if (m.d.y() > 0.5 * L_.y()) {
    m.d.y() -= L_.y();
    m.d.x() -= offset_;
    m.shift = -1;
  } else if (m.d.y() < -0.5 * L_.y()) {
    m.d.y() += L_.y();
    m.d.x() += offset_;
    m.shift = +1;
  }
  m.d.x() = nearest_periodic(m.d.x(), L_.x());
  m.d.z() = nearest_periodic(m.d.z(), L_.z());
  return m;
}

Vec3 LeesEdwardsBox::wrap(Vec3 x) const {
  const double ny = std::floor(x.y() / L_.y());
  if (ny != 0.0) {
    x.y() -= ny * L_.y();
    x.x() -= ny * offset_;
  }
  x.x() = into_cell(x.x(), L_.x());
  x.y() = into_cell(x.y(), L_.y());
  x.z() = into_cell(x.z(), L_.z());
  return x;
}

}  // namespace stribeck
