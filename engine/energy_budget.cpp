#include "engine/energy_budget.hpp"

#include <algorithm>
#include <cmath>

#include "assembly/pair_block.hpp"
#include "engine/interactions.hpp"
#include "physics/van_der_waals_attraction.hpp"

namespace stribeck {

namespace {
constexpr double kPi = 3.14159265358979323846;

// ∫_h^{h_end} of F0 exp(-(h'-h0)/ℓ) with its plateau F0 below h0 (docs/model.md §4.1).
double exponential_potential(const ExponentialRepulsionParameters& s, double h, double ai, double aj) {
  if (h >= s.range) return 0.0;
  const double size = s.derjaguin ? 2.0 * ai * aj / (ai + aj) : 1.0;
  const double tail = std::exp(-(s.range - s.onset) / s.length);
  if (h > s.onset) return size * s.force * s.length * (std::exp(-(h - s.onset) / s.length) - tail);
  return size * s.force * (s.length * (1.0 - tail) + (s.onset - h));
}

// ∫_h^{range} of -F_A/((h'-h_r)² + ε) (docs/model.md §4.2): negative, attractive.
double vdw_potential(const VanDerWaalsParameters& s, double h) {
  if (h >= s.range) return 0.0;
  const double root = std::sqrt(s.epsilon);
  return -s.strength / root * (std::atan((s.range - s.offset) / root) - std::atan((h - s.offset) / root));
}

// ∫_0^δ F_n dδ' of the asperity's normal law (docs/model.md §4.3), δ = h_r - h.
double contact_potential(const AsperityContactParameters& s, double h) {
  const double delta = s.asperity_height - h;
  if (delta <= 0) return 0.0;
  if (s.normal == NormalLaw::linear) return 0.5 * s.kn * delta * delta;
  return 0.4 * s.kn * s.delta_c * std::pow(delta / s.delta_c, 2.5);
}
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
      if (!r.active()) continue;
      if (r.has_resistance) {
        // Lubrication acts on V' + V_E (docs/model.md §3); the force is −R_pair (V' + V_E).
        const Vector12 strained = v + strain_velocity(g.n, g.ai, g.aj, shear_rate);
        e.lubrication -= assembler.end_of_step_force(c, p, velocity).dot(strained);
        continue;
      }
      e.normal -= assembler.end_of_step_force(c, p, velocity, Assembler::ForcePart::normal).dot(total);
      if (r.tangential_force.squaredNorm() == 0 && r.tangential_stiffness == 0 && !r.has_tangential_tangent()) continue;
      const double power = -assembler.end_of_step_force(c, p, velocity, Assembler::ForcePart::tangential).dot(total);
      // A contact assembled without a tangential stiffness applies its Coulomb force: it slides.
      const bool sliding = r.tangential_stiffness == 0 && !r.has_tangential_tangent();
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

double StoredEnergy::pair_law(const std::string& component, double h, double ai, double aj) const {
  const InteractionSections& s = scene_.interactions;
  if (component == "dlvo" && s.has("repulsion"))
    return exponential_potential(*s.find<ExponentialRepulsionParameters>("repulsion"), h, ai, aj);
  if (component == "nondlvo" && s.has("nondlvo"))
    return exponential_potential(*s.find<ExponentialRepulsionParameters>("nondlvo"), h, ai, aj);
  if (component == "vdw" && s.has("vdw")) return vdw_potential(*s.find<VanDerWaalsParameters>("vdw"), h);
  if (component == "contact" && contact_section(scene_)) return contact_potential(*contact_section(scene_), h);
  return 0.0;
}

double StoredEnergy::total(const Assembler& assembler) const {
  double kt = 0;
  if (const AsperityContactParameters* contact = contact_section(scene_)) kt = contact->spring_stiffness();
  double sum = 0;
  const auto& components = assembler.components();
  for (std::size_t p = 0; p < assembler.pair_count(); ++p) {
    const PairGeometry& g = assembler.geometry(p);
    for (std::size_t c = 0; c < components.size(); ++c) {
      sum += pair_law(components[c]->name(), g.h, g.ai, g.aj);
      const PairResponse& r = assembler.response(c, p);
      if (kt > 0 && components[c]->name() == "contact") sum += r.tangential_force.squaredNorm() / (2.0 * kt);
    }
  }
  return sum;
}

}  // namespace stribeck
