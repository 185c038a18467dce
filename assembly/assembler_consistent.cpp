// The Assembler's part of the consistent backward-Euler contact step (docs/model.md §5.12): Newton's
// linearisation about an iterate (V, λ), the friction half of the Newton update, and the full residual the
// step must bring to zero.
#include <algorithm>
#include <cmath>

#include "assembly/assembler.hpp"

namespace stribeck {

Vec3 Assembler::trial_spring(std::size_t p, const Vector12& v) const {
  const PairGeometry& g = geometry_[p];
  return start_spring(p) + params_.dt * (tangential_operator(g.n, g.ai, g.aj) * v);
}

Vec3 Assembler::start_spring(std::size_t p) const {
  const PairHistory* h = history(static_cast<std::size_t>(friction_component_), p);
  return h ? components_[friction_component_]->spring(*h) : Vec3::Zero();
}

double Assembler::slip_mobility(std::size_t p) const {
  // Translation 1/a of each sphere and rotation a² · 3/(4a³) about the contact point (docs/model.md §5.12).
  const PairGeometry& g = geometry_[p];
  return 1.75 * (1.0 / g.ai + 1.0 / g.aj);
}

// ρ: the friction force per slip that the two spheres' drag alone would answer with within the step, times
// time.augmentation, at most k_t (docs/model.md §5.12). It shapes Newton's path, not the solution.
double Assembler::augmented_stiffness(std::size_t p, double kt) const {
  return std::min(kt, augmentation_ / (params_.dt * slip_mobility(p)));
}

std::vector<Vec3> Assembler::assembled_friction(const Eigen::VectorXd& velocity) const {
  std::vector<Vec3> out(pairs_.size(), Vec3::Zero());
  if (friction_component_ < 0) return out;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const PairResponse& r = responses_[friction_component_][p];
    out[p] = r.tangential_force;
    if (r.tangential_stiffness > 0) {
      const PairGeometry& g = geometry_[p];
      const Vector12 v = gather(p, velocity) + affine_velocity(g.d, params_.shear_rate);
      out[p] += params_.dt * r.tangential_stiffness * (tangential_operator(g.n, g.ai, g.aj) * v);
    }
  }
  return out;
}

// The pair's end-of-step gap change from `velocity` to `predicted`, as a rate over the step: given to a law's own
// new-contact rule, it makes the law take the secant to the predicted gap.
PairKinematics Assembler::closing_to(std::size_t p, const PairGeometry& at, const Eigen::VectorXd& predicted) const {
  PairKinematics closing;
  const Vector12 vp = gather(p, predicted) + affine_velocity(geometry_[p].d, params_.shear_rate);
  closing.normal = (ahead(p, vp, true).h - at.h) / params_.dt;
  return closing;
}

int Assembler::stiff_secants(const Eigen::VectorXd& velocity, const Eigen::VectorXd& predicted) const {
  int count = 0;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Vector12 v = gather(p, velocity) + affine_velocity(geometry_[p].d, params_.shear_rate);
    const PairGeometry at = ahead(p, v, true);
    const PairKinematics closing = closing_to(p, at, predicted);
    if (!(closing.normal < 0)) continue;
    for (std::size_t c = 0; c < components_.size(); ++c) {
      if (responses_[c][p].has_resistance) continue;
      PairHistory copy = history_copy(c, p);
      const double secant = components_[c]->evaluate(at, closing, params_.dt, copy).normal_stiffness;
      if (secant > 2.0 * law_ahead(c, p, at).normal_stiffness) ++count;
    }
  }
  return count;
}

void Assembler::linearise_consistent(const std::vector<double>& radii, const Eigen::VectorXd& velocity,
                                     const std::vector<Vec3>& friction, const Eigen::VectorXd* external,
                                     double augmentation, bool full, const Eigen::VectorXd* predicted) {
  const double dt = params_.dt;
  augmentation_ = augmentation;
  if (friction_lin_.empty()) friction_lin_.assign(pairs_.size(), FrictionLinearisation{});
  std::vector<Eigen::Triplet<double>> correction;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const PairGeometry& g = geometry_[p];
    const Vector12 v = gather(p, velocity) + affine_velocity(g.d, params_.shear_rate);
    const PairGeometry at = ahead(p, v, true);
    law_direction_[p] = at.n;
    const double rate = normal_operator(at.n).dot(v);
    const PairKinematics closing = predicted ? closing_to(p, at, *predicted) : PairKinematics{};
    double central_force = 0, excluded_stiffness = 0;
    for (std::size_t c = 0; c < components_.size(); ++c) {
      PairResponse& r = responses_[c][p];
      if (r.has_resistance) continue;
      // The law's value and tangent at the end-of-step separation, in the x^n form F - dt k b·(V + V_aff).
      PairHistory copy = history_copy(c, p);
      const PairResponse law = components_[c]->evaluate(at, closing, dt, copy);
      r.normal_force = law.normal_force + dt * law.normal_stiffness * rate;
      r.normal_stiffness = law.normal_stiffness;
      central_force += law.normal_force;
      excluded_stiffness += law.explicit_stiffness;
      r.tangential_force.setZero();
      r.tangential_stiffness = 0;
      r.tangential_per_normal.setZero();
      if (static_cast<int>(c) != friction_component_) continue;
      const double kt = components_[c]->spring_stiffness();
      const CoulombLimit limit = limit_at(p, at);
      const double rho = augmented_stiffness(p, kt);
      FrictionLinearisation& f = friction_lin_[p];
      f.law = augmented_return(friction[p], trial_spring(p, v), g.n, limit.limit, kt, rho);
      f.rate = rate;
      f.coupling = 0;
      // λ' = constant + T (ξ_n + dt S V') + ŝ (c' - c): the spring part in the x^n form of the springs.
      r.tangential_force = f.law.constant + f.law.tangent * start_spring(p);
      if (full && f.law.branch == FrictionBranch::slip && law.normal_stiffness > 0 && limit.per_normal != 0) {
        // c' - c = (dc/dF_n)(F_n' - F_n) = -(dc/dF_n) dt k'_n (b·V' - rate): the implicit-sliding coupling's form.
        f.coupling = limit.per_normal * dt * law.normal_stiffness;
        r.tangential_per_normal = limit.per_normal * f.law.direction;
        r.tangential_force += f.coupling * rate * f.law.direction;
      }
    }
    if (!full || (central_force == 0 && excluded_stiffness == 0)) continue;
    // F n along d = d0 + dt (U_j - U_i) has the derivative dt [-k nnᵀ + (F/r)(I - nnᵀ)] in U_j; the SPD matrix
    // holds dt k_spd nnᵀ, the rest goes here, with the sign pattern of the pair's translations.
    const Mat3 K = dt * (excluded_stiffness * at.n * at.n.transpose() -
                         central_force / at.r * (Mat3::Identity() - at.n * at.n.transpose()));
    const int base[2] = {6 * g.i, 6 * g.j};
    for (int row = 0; row < 2; ++row)
      for (int col = 0; col < 2; ++col)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            correction.emplace_back(base[row] + a, base[col] + b, (row == col ? 1.0 : -1.0) * K(a, b));
  }
  friction_linearised_ = friction_component_ >= 0;  // every pair's f.law is set: its tangent enters the system
  build_system(radii, external);
  if (correction.empty()) return;
  const Eigen::Index n = rhs_.size();
  correction_.resize(n, n);
  correction_.setFromTriplets(correction.begin(), correction.end());
  correction_point_ = velocity;
  if (coupling_.size() == 0) coupling_.resize(n, n);
  coupling_ += correction_;
  // Linearised about V: the correction's share of the force is -K (V' - V).
  rhs_ += correction_ * velocity;
}

std::vector<Vec3> Assembler::friction_update(const Eigen::VectorXd& solved) const {
  std::vector<Vec3> out(pairs_.size(), Vec3::Zero());
  if (friction_component_ < 0 || friction_lin_.empty()) return out;  // no linearisation since the rebuild
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const FrictionLinearisation& f = friction_lin_[p];
    if (f.law.branch == FrictionBranch::free) continue;
    const Vector12 v = gather(p, solved) + affine_velocity(geometry_[p].d, params_.shear_rate);
    out[p] = f.law.constant + f.law.tangent * trial_spring(p, v);
    if (f.coupling != 0)
      out[p] -= f.coupling * (normal_operator(law_direction_[p]).dot(v) - f.rate) * f.law.direction;
  }
  return out;
}

// The assembled residual b - (A + C) V holds every law linearised about the last linearisation point; swapping
// each normal law's linearisation for its value at the end-of-step separation V gives, and each linearised
// friction force for λ, gives the residual of the nonlinear step, with one product and one law evaluation per
// pair (as exact_residual).
Assembler::ConsistentResidual Assembler::consistent_residual(const Eigen::VectorXd& velocity,
                                                            const std::vector<Vec3>& friction) const {
  const double dt = params_.dt;
  ConsistentResidual out;
  Eigen::VectorXd product(velocity.size());
  pattern_.matrix().multiply(velocity.data(), product.data());
  if (has_coupling()) product.noalias() += coupling_ * velocity;
  out.balance = rhs_ - product;
  // b - (A + C) V holds -K (V - V^k) of the correction's linearisation; the exact laws below replace it.
  if (correction_.nonZeros() > 0) out.balance.noalias() += correction_ * (velocity - correction_point_);
  out.friction.assign(pairs_.size(), Vec3::Zero());
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const PairGeometry& g = geometry_[p];
    const Vector12 v = gather(p, velocity) + affine_velocity(g.d, params_.shear_rate);
    const PairGeometry at = ahead(p, v, true);
    const Vector12 b_law = normal_operator(law_direction_[p]), b_at = normal_operator(at.n);
    const double rate = b_law.dot(v);
    Vector12 f = Vector12::Zero();
    for (std::size_t c = 0; c < components_.size(); ++c) {
      const PairResponse& lin = responses_[c][p];
      if (lin.has_resistance) continue;
      f += normal_law_correction(c, p, at, b_law, b_at, rate);  // the consistent step is implicit
      if (static_cast<int>(c) != friction_component_) continue;
      const Vec3 trial = trial_spring(p, v);
      Vec3 linearised_friction = lin.tangential_force;
      if (const Mat3* tangent = tangential_tangent(c, p)) linearised_friction += *tangent * (trial - start_spring(p));
      if (lin.tangential_per_normal.squaredNorm() > 0 && lin.normal_stiffness > 0)
        linearised_friction -= dt * lin.normal_stiffness * rate * lin.tangential_per_normal;
      f += generalised_force(g, 0.0, friction[p] - linearised_friction);
      const PairInteraction& contact = *components_[c];
      const double kt = contact.spring_stiffness();
      // The ρ Newton linearised with, so that the merit's G is the function Newton's direction solves for.
      const double rho = augmented_stiffness(p, kt);
      const CoulombLimit limit = contact.coulomb_limit(at);
      out.friction[p] = friction[p] - augmented_return(friction[p], trial, g.n, limit.limit, kt, rho).projected;
    }
    out.balance.segment<6>(6 * pairs_[p].i) += f.head<6>();
    out.balance.segment<6>(6 * pairs_[p].j) += f.tail<6>();
  }
  return out;
}

std::vector<FrictionBranch> Assembler::friction_branches() const {
  std::vector<FrictionBranch> out(pairs_.size(), FrictionBranch::free);
  for (std::size_t p = 0; p < friction_lin_.size(); ++p) out[p] = friction_lin_[p].law.branch;
  return out;
}

void Assembler::accept_consistent(const Eigen::VectorXd& velocity) {
  if (friction_component_ < 0) return;
  const auto c = static_cast<std::size_t>(friction_component_);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Vector12 v = gather(p, velocity) + affine_velocity(geometry_[p].d, params_.shear_rate);
    PairHistory scratch;
    components_[c]->accept_spring(ahead(p, v, true), trial_spring(p, v), history_of(c, p, scratch));
  }
}

}  // namespace stribeck
