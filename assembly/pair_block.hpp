// 12×12 pair blocks and 12-vectors in the generalised velocity (U_i, Ω_i, U_j, Ω_j) of one pair.
#pragma once

#include <Eigen/Dense>

#include "physics/pair_interaction.hpp"

namespace stribeck {

using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix3x12 = Eigen::Matrix<double, 3, 12>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Ball–Melrose resistance block of docs/model.md §3 (force = -block · velocity).
Matrix12 resistance_block(const Vec3& n, const LubricationScalars& s);
// resistance_block(n, s) · v without forming the block: a fifth of the work where only the product is wanted
// (the right-hand side's strain forcing, the stress, the residuals).
Vector12 resistance_force(const Vec3& n, const LubricationScalars& s, const Vector12& v);
// b = (-n, 0, n, 0): b·V is the rate of separation n·(U_j - U_i).
Vector12 normal_operator(const Vec3& n);
// S = Q[-I, a_i[n]×, I, a_j[n]×]: S V is the tangential slip velocity w of docs/model.md §4.4.
Matrix3x12 tangential_operator(const Vec3& n, double ai, double aj);
// Pair velocity of the imposed strain alone, (0, 0, E∞·(a_i+a_j)n, 0): its lubrication force is the
// strain forcing F^E = -R V (docs/model.md §3).
Vector12 strain_velocity(const Vec3& n, double ai, double aj, double shear_rate);
// Full affine pair velocity (translation γ̇ d_y e_x of j relative to i, both spinning at Ω∞): what the
// contact springs see of the imposed flow, Lees–Edwards jump included through the image separation d.
Vector12 affine_velocity(const Vec3& d, double shear_rate);
// The pair's generalised force from a central force (along n, repulsive > 0) and a tangential force on i.
Vector12 generalised_force(const PairGeometry& g, double normal_force, const Vec3& tangential_force);
// Relative motion of the pair from its generalised velocity.
PairKinematics pair_kinematics(const PairGeometry& g, const Vector12& v);

}  // namespace stribeck
