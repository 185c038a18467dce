#include "engine/stress.hpp"

#include <cmath>

namespace stribeck {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Mat3 StressBreakdown::group_total(StressGroup g) const {
  Mat3 s = Mat3::Zero();
  for (std::size_t c = 0; c < by_component.size(); ++c)
    if (groups[c] == g) s += by_component[c];
  return s;
}

Mat3 StressBreakdown::total() const {
  Mat3 s = solvent;
  for (const Mat3& m : by_component) s += m;
  return s;
}

StressBreakdown compute_stress(const Assembler& assembler, const Eigen::VectorXd& velocity, double volume,
                               double shear_rate) {
  StressBreakdown out;
  const auto& components = assembler.components();
  for (const auto* c : components) {
    out.names.push_back(c->name());
    out.groups.push_back(c->group());
  }
  out.by_component.assign(components.size(), Mat3::Zero());
  for (std::size_t p = 0; p < assembler.pair_count(); ++p) {
    const PairGeometry& g = assembler.geometry(p);
    for (std::size_t c = 0; c < components.size(); ++c) {
      if (!assembler.response(c, p).active()) continue;
      const Vec3 f_i = assembler.end_of_step_force(c, p, velocity).head<3>();
      const Vec3 r_ij = components[c]->group() == StressGroup::hydrodynamic ? Vec3(-(g.ai + g.aj) * g.n) : Vec3(-g.d);
      const Mat3 rf = r_ij * f_i.transpose();
      out.by_component[c] -= 0.5 * (rf + rf.transpose());
    }
  }
  for (Mat3& m : out.by_component) m /= volume;
  const double eta0 = 1.0 / (6.0 * kPi);
  out.solvent(0, 1) = out.solvent(1, 0) = eta0 * shear_rate;
  return out;
}

double relative_viscosity(const Mat3& sigma, double shear_rate) { return 6.0 * kPi * sigma(0, 1) / shear_rate; }

}  // namespace stribeck
