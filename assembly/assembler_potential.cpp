// The Assembler's part of the consistent step's potential globalisation (docs/model.md §5.12, "Globalisation"):
// with the Coulomb limits frozen, the backward-Euler step is the stationary point of an incremental potential
// Φ(V); these are its lagged limits, its friction forces and its change along a Newton direction.
#include <algorithm>
#include <cmath>

#include "assembly/assembler.hpp"

namespace stribeck {

namespace {
// ψ_c(ξ): the energy of a spring k_t ξ capped at c, ½ k_t |ξ|² inside the cap and c|ξ| - c²/(2k_t) beyond it
// (the Huber function). Its gradient in ξ is the return mapping Π_c(k_t ξ).
double capped_spring_energy(const Vec3& trial, double limit, double kt) {
  const double length = trial.norm();
  if (kt * length <= limit) return 0.5 * kt * length * length;
  return limit * length - limit * limit / (2.0 * kt);
}
}  // namespace

std::vector<double> Assembler::coulomb_limits(const Eigen::VectorXd& velocity) const {
  std::vector<double> out(pairs_.size(), 0.0);
  if (friction_component_ < 0) return out;
  const PairInteraction& contact = *components_[friction_component_];
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Vector12 v = gather(p, velocity) + affine_velocity(geometry_[p].d, params_.shear_rate);
    out[p] = contact.coulomb_limit(ahead(p, v, true)).limit;
  }
  return out;
}

CoulombLimit Assembler::limit_at(std::size_t p, const PairGeometry& at) const {
  const CoulombLimit limit = components_[friction_component_]->coulomb_limit(at);
  if (frozen_limits_.empty()) return limit;
  return {frozen_limits_[p], 0.0};  // lagged: no dependence on the iterate's normal force
}

std::vector<Vec3> Assembler::spring_forces(const Eigen::VectorXd& velocity) const {
  std::vector<Vec3> out(pairs_.size(), Vec3::Zero());
  if (friction_component_ < 0) return out;
  const double kt = components_[friction_component_]->spring_stiffness();
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Vector12 v = gather(p, velocity) + affine_velocity(geometry_[p].d, params_.shear_rate);
    out[p] = return_mapping(trial_spring(p, v), limit_at(p, ahead(p, v, true)).limit, kt);
  }
  return out;
}

Eigen::VectorXd Assembler::hydrodynamic_load(const Eigen::VectorXd* external) const {
  Eigen::VectorXd load = external ? *external : Eigen::VectorXd::Zero(rhs_.size());
  for (std::size_t c = 0; c < components_.size(); ++c)
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      const PairResponse& r = responses_[c][p];
      if (!r.has_resistance) continue;
      const PairGeometry& g = geometry_[p];
      const Vector12 f = -resistance_force(g.n, r.resistance, strain_velocity(g.n, g.ai, g.aj, params_.shear_rate));
      load.segment<6>(6 * g.i) += f.head<6>();
      load.segment<6>(6 * g.j) += f.tail<6>();
    }
  return load;
}

// The laws' part of dt Φ at the pair velocities V + α d: every non-hydrodynamic law's energy at the end-of-step
// separation and each contact's capped spring energy, with the magnitude of the terms for the round-off bound.
Assembler::PotentialTerms Assembler::pair_energies(const Eigen::VectorXd& velocity, const Eigen::VectorXd& direction,
                                                   double alpha) const {
  PotentialTerms out;
  const double kt = friction_component_ >= 0 ? components_[friction_component_]->spring_stiffness() : 0.0;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Vector12 v =
        gather(p, velocity) + alpha * gather(p, direction) + affine_velocity(geometry_[p].d, params_.shear_rate);
    const PairGeometry at = ahead(p, v, true);
    for (std::size_t c = 0; c < components_.size(); ++c) {
      if (responses_[c][p].has_resistance) continue;
      const double e = components_[c]->stored_energy(at, PairResponse{});
      out.value += e;
      out.magnitude += std::abs(e);
    }
    if (friction_component_ < 0) continue;
    const double e = capped_spring_energy(trial_spring(p, v), limit_at(p, at).limit, kt);
    out.value += e;
    out.magnitude += e;
  }
  return out;
}

Assembler::PotentialLine Assembler::potential_line(const std::vector<double>& radii, const Eigen::VectorXd& velocity,
                                                   const Eigen::VectorXd& direction,
                                                   const Eigen::VectorXd* external) const {
  PotentialLine line;
  const Eigen::VectorXd Rd = apply_resistance(radii, direction);
  line.hydrodynamic_slope = direction.dot(apply_resistance(radii, velocity) - hydrodynamic_load(external));
  line.hydrodynamic_curvature = direction.dot(Rd);
  const PotentialTerms start = pair_energies(velocity, direction, 0.0);
  line.laws_at_start = start.value;
  line.magnitude = start.magnitude / params_.dt + 0.5 * std::abs(velocity.dot(apply_resistance(radii, velocity)));
  return line;
}

double Assembler::potential_change(const PotentialLine& line, const Eigen::VectorXd& velocity,
                                   const Eigen::VectorXd& direction, double alpha) const {
  const double laws = pair_energies(velocity, direction, alpha).value - line.laws_at_start;
  return alpha * line.hydrodynamic_slope + 0.5 * alpha * alpha * line.hydrodynamic_curvature + laws / params_.dt;
}

}  // namespace stribeck
