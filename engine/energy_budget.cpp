#include "engine/energy_budget.hpp"

#include <algorithm>
#include <cmath>

#include "assembly/pair_block.hpp"

namespace stribeck {

namespace {
constexpr double kPi = 3.14159265358979323846;

}  // namespace

EnergyRates energy_rates(const Assembler& assembler, const Eigen::VectorXd& velocity, const std::vector<double>& radii,
                         const StressBreakdown& stress, double volume, double shear_rate) {
  EnergyRates e;
  e.input = stress.total()(0, 1) * shear_rate * volume;
  e.solvent = shear_rate * shear_rate * volume / (6.0 * kPi);  // η0 = 1/(6π) (docs/model.md §1)
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double a = radii[i];
    e.drag += a * velocity.segment<3>(6 * i).squaredNorm() + 4.0 / 3.0 * a * a * a * velocity.segment<3>(6 * i + 3).squaredNorm();
  }
  const auto& components = assembler.components();
  for (std::size_t p = 0; p < assembler.pair_count(); ++p) {
    const PairGeometry& g = assembler.geometry(p);
    const Vector12 v = assembler.gather(p, velocity);
    const Vector12 total = v + affine_velocity(g.d, shear_rate);
    for (std::size_t c = 0; c < components.size(); ++c) {
      const PairResponse& r = assembler.response(c, p);
      if (!assembler.active(c, p)) continue;
      if (r.has_resistance) {
        // Lubrication acts on V' + V_E (docs/model.md §3); the force is −R_pair (V' + V_E).
        const Vector12 strained = v + strain_velocity(g.n, g.ai, g.aj, shear_rate);
        e.lubrication -= assembler.end_of_step_force(c, p, velocity).dot(strained);
        continue;
      }
      e.normal -= assembler.end_of_step_force(c, p, velocity, Assembler::ForcePart::normal).dot(total);
      const bool tangent = assembler.tangential_tangent(c, p) != nullptr;
      if (r.tangential_force.squaredNorm() == 0 && r.tangential_stiffness == 0 && !tangent) continue;
      const double power = -assembler.end_of_step_force(c, p, velocity, Assembler::ForcePart::tangential).dot(total);
      // A contact assembled without a tangential stiffness applies its Coulomb force: it slides.
      const bool sliding = r.tangential_stiffness == 0 && !tangent;
      if (!sliding) {
        e.spring += power;
        continue;
      }
      e.slip += power;
      ++e.sliding_contacts;
      if (power < 0) ++e.negative_slips;
      e.least_slip = std::min(e.least_slip, power);
    }
  }
  return e;
}

double stored_energy(const Assembler& assembler) {
  double sum = 0;
  const auto& components = assembler.components();
  for (std::size_t p = 0; p < assembler.pair_count(); ++p)
    for (std::size_t c = 0; c < components.size(); ++c)
      sum += components[c]->stored_energy(assembler.geometry(p), assembler.response(c, p));
  return sum;
}

}  // namespace stribeck
