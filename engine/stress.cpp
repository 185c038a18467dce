#include "engine/stress.hpp"

#include <algorithm>
#include <cmath>

#include "solver/rank_reduction.hpp"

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
  auto add = [](Mat3& sigma, const Vec3& r_ij, const Vec3& f_i) {
    const Mat3 rf = r_ij * f_i.transpose();
    sigma -= 0.5 * (rf + rf.transpose());
  };
  std::vector<std::size_t> contact_components;
  for (std::size_t c = 0; c < components.size(); ++c)
    if (components[c]->group() == StressGroup::contact) {
      contact_components.push_back(c);
      out.details.push_back({components[c]->name() + "_normal", Mat3::Zero()});
      out.details.push_back({components[c]->name() + "_tangential", Mat3::Zero()});
    }
  // A contact component's first entry in details (normal, then tangential); none for the others.
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> detail_slot(components.size(), kNone);
  for (std::size_t k = 0; k < contact_components.size(); ++k) detail_slot[contact_components[k]] = 2 * k;
  for (std::size_t p = 0; p < assembler.pair_count(); ++p) {
    if (!assembler.counted(p)) continue;
    const PairGeometry& g = assembler.geometry(p);
    for (std::size_t c = 0; c < components.size(); ++c) {
      if (!assembler.active(c, p)) continue;
      const Assembler::EndOfStepForces f = assembler.end_of_step_forces(c, p, velocity);
      const bool hydro = components[c]->group() == StressGroup::hydrodynamic;
      const Vec3 r_ij = hydro ? Vec3(-(g.ai + g.aj) * g.n) : Vec3(-g.d);
      add(out.by_component[c], r_ij, f.total().head<3>());
      if (detail_slot[c] == kNone) continue;
      add(out.details[detail_slot[c]].second, -g.d, f.normal.head<3>());
      add(out.details[detail_slot[c] + 1].second, -g.d, f.tangential.head<3>());
    }
  }
  if (assembler.distributed()) {  // each rank summed the pairs it counts
    std::vector<double> sums;
    for (const Mat3& m : out.by_component) sums.insert(sums.end(), m.data(), m.data() + 9);
    for (const auto& d : out.details) sums.insert(sums.end(), d.second.data(), d.second.data() + 9);
    sum_over_ranks(sums);
    std::size_t k = 0;
    for (Mat3& m : out.by_component) std::copy_n(sums.begin() + 9 * k++, 9, m.data());
    for (auto& d : out.details) std::copy_n(sums.begin() + 9 * k++, 9, d.second.data());
  }
  for (auto& d : out.details) d.second /= volume;
  for (Mat3& m : out.by_component) m /= volume;
  const double eta0 = 1.0 / (6.0 * kPi);
  out.solvent(0, 1) = out.solvent(1, 0) = eta0 * shear_rate;
  return out;
}

double relative_viscosity(const Mat3& sigma, double shear_rate) { return 6.0 * kPi * sigma(0, 1) / shear_rate; }

}  // namespace stribeck
