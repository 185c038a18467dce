// docs/model.md §3: resistance functions, the Ball–Melrose pair block and its exact properties.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "assembly/pair_block.hpp"
#include "physics/resistance_functions.hpp"
#include "test_support.hpp"

using namespace stribeck;

TEST_CASE("g-functions match the docs/model.md §3 table at λ = 1 and 1.4", "[resistance]") {
  // Table values are quoted to 6 digits; 1e-6 absolute is the table's own precision.
  CHECK(g_xa(1.0) == Approx(0.25).margin(1e-12));
  CHECK(g_ya(1.0) == Approx(1.0 / 6.0).margin(1e-12));
  CHECK(g_yb(1.0) == Approx(-0.25).margin(1e-12));
  CHECK(g_yc11(1.0) == Approx(0.2).margin(1e-12));
  CHECK(g_yc12(1.0) == Approx(0.05).margin(1e-12));
  CHECK(g_xa(1.4) == Approx(0.283565).margin(1e-6));
  CHECK(g_ya(1.4) == Approx(0.197685).margin(1e-6));
  CHECK(g_yb(1.4) == Approx(-0.2625).margin(1e-6));
  CHECK(g_yc11(1.4) == Approx(0.233333).margin(1e-6));
  CHECK(g_yc12(1.4) == Approx(0.081667).margin(1e-6));
}

TEST_CASE("squeeze term reduces to 6πη0 (a_i a_j/(a_i+a_j))²/h at δ = 0", "[resistance]") {
  LubricationParameters p;
  p.regularization = 0.0;
  const double ai = 1.0, aj = 1.4, h = 0.01;
  const double expected = std::pow(ai * aj / (ai + aj), 2) / h;  // 6πη0 = 1
  CHECK(lubrication_scalars(ai, aj, h, p).xa == Approx(expected).epsilon(1e-12));
}

TEST_CASE("i↔j symmetry: swapping the spheres permutes the pair block", "[resistance]") {
  std::mt19937_64 rng(7);
  LubricationParameters p;
  for (double lambda : {1.0, 1.4, 1.0 / 1.4}) {
    const double ai = 1.0, aj = lambda;
    const LubricationScalars s = lubrication_scalars(ai, aj, 0.013, p);
    const LubricationScalars t = lubrication_scalars(aj, ai, 0.013, p);
    CHECK(t.xa == Approx(s.xa).epsilon(1e-12));
    CHECK(t.ya == Approx(s.ya).epsilon(1e-12));
    CHECK(t.yb_ii == Approx(-s.yb_jj).epsilon(1e-12));
    CHECK(t.yb_jj == Approx(-s.yb_ii).epsilon(1e-12));
    CHECK(t.yc_ii == Approx(s.yc_jj).epsilon(1e-12));
    CHECK(t.yc_ij == Approx(s.yc_ij).epsilon(1e-12));
    const Vec3 n = testing::random_unit(rng);
    const Matrix12 R = resistance_block(n, s);
    const Matrix12 Rswapped = resistance_block(-n, t);
    Matrix12 P = Matrix12::Zero();  // swaps (U_i, Ω_i) with (U_j, Ω_j)
    P.block<6, 6>(0, 6).setIdentity();
    P.block<6, 6>(6, 0).setIdentity();
    CHECK((P * Rswapped * P.transpose() - R).norm() <= 1e-12 * R.norm());
  }
}

TEST_CASE("pair block: symmetric, PSD, rigid translation and rotation in its null space", "[resistance]") {
  std::mt19937_64 rng(11);
  LubricationParameters p;
  for (double lambda : {1.0, 1.4, 1.0 / 1.4}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double ai = 1.0, aj = lambda;
      const Vec3 n = testing::random_unit(rng);
      const double h = 0.0;  // rigid rotation is in the null space exactly when r = a_i + a_j
      const Matrix12 R = resistance_block(n, lubrication_scalars(ai, aj, h, p));
      const double scale = R.norm();
      CHECK((R - R.transpose()).norm() <= 1e-13 * scale);
      Eigen::SelfAdjointEigenSolver<Matrix12> eig(R);
      CHECK(eig.eigenvalues().minCoeff() >= -1e-12 * scale);

      const Vec3 U = testing::random_unit(rng);
      Vector12 translation = Vector12::Zero();
      translation.segment<3>(0) = U;
      translation.segment<3>(6) = U;
      CHECK((R * translation).norm() <= 1e-12 * scale);

      // Rigid rotation Ω about the point c: U_α = Ω × (x_α - c), with x_i = 0, x_j = (a_i + a_j) n.
      const Vec3 omega = testing::random_unit(rng), c = testing::random_unit(rng);
      const Vec3 xj = (ai + aj) * n;
      Vector12 rotation;
      rotation << omega.cross(-c), omega, omega.cross(xj - c), omega;
      CHECK((R * rotation).norm() <= 1e-12 * scale);
    }
  }
}

TEST_CASE("strain identity: lubrication sees only the strain part of the affine flow", "[resistance]") {
  // At contact the full affine motion (U∞(x_α), Ω∞) differs from (0,0,E∞·(a_i+a_j)n,0) by a rigid motion,
  // which the block annihilates: both give the same force F^E = -R V_aff.
  std::mt19937_64 rng(3);
  LubricationParameters p;
  const double rate = 0.7;
  for (double lambda : {1.0, 1.4, 1.0 / 1.4}) {
    const double ai = 1.0, aj = lambda;
    const Vec3 n = testing::random_unit(rng);
    const Vec3 xi = Vec3(0.3, -1.2, 0.5), xj = xi + (ai + aj) * n;
    const Matrix12 R = resistance_block(n, lubrication_scalars(ai, aj, 0.0, p));
    auto u_inf = [&](const Vec3& x) { return Vec3(rate * x.y(), 0, 0); };
    const Vec3 om(0, 0, -0.5 * rate);
    Vector12 full;
    full << u_inf(xi), om, u_inf(xj), om;
    const Vector12 strain = strain_velocity(n, ai, aj, rate);
    CHECK((R * full - R * strain).norm() <= 1e-12 * (R * strain).norm());
  }
}

TEST_CASE("virial identity and dissipation of the lubrication stress", "[resistance]") {
  // S = -sym(r_ij ⊗ F_i) with r_ij = -(a_i+a_j) n equals -Σ_α sym(x_α ⊗ F_α) (forces are equal and opposite),
  // and S : E∞ equals the dissipation V_aff·R·V_aff >= 0.
  std::mt19937_64 rng(5);
  LubricationParameters p;
  const double rate = 1.3;
  for (double lambda : {1.0, 1.4, 1.0 / 1.4}) {
    const double ai = 1.0, aj = lambda;
    const Vec3 n = testing::random_unit(rng);
    const Vec3 xi = Vec3(2.0, 0.1, -0.4), xj = xi + (ai + aj) * n;
    const Matrix12 R = resistance_block(n, lubrication_scalars(ai, aj, 0.0, p));
    const Vector12 v = strain_velocity(n, ai, aj, rate);
    const Vector12 F = -R * v;
    const Vec3 Fi = F.segment<3>(0), Fj = F.segment<3>(6);
    CHECK((Fi + Fj).norm() <= 1e-12 * Fi.norm());
    auto sym = [](const Mat3& m) { return Mat3(0.5 * (m + m.transpose())); };
    const Mat3 S_pair = -sym(Vec3(-(ai + aj) * n) * Fi.transpose());
    const Mat3 S_particles = -sym(xi * Fi.transpose() + xj * Fj.transpose());
    CHECK((S_pair - S_particles).norm() <= 1e-12 * S_pair.norm());
    Mat3 E = Mat3::Zero();
    E(0, 1) = E(1, 0) = 0.5 * rate;
    const double power = (S_pair.array() * E.array()).sum();
    CHECK(power == Approx(v.dot(R * v)).epsilon(1e-12));
    CHECK(power > 0);
  }
}

TEST_CASE("resistance_force is the block's product, written out", "[resistance]") {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LubricationParameters p;
  for (double lambda : {1.0, 1.4, 1.0 / 1.4}) {
    for (double h : {0.0, 1e-3, 0.05, 0.4}) {
      const Vec3 n = testing::random_unit(rng);
      const LubricationScalars s = lubrication_scalars(1.0, lambda, h, p);
      Vector12 v;
      for (int k = 0; k < 12; ++k) v(k) = u(rng);
      const Vector12 block = resistance_block(n, s) * v;
      CHECK((resistance_force(n, s, v) - block).norm() <= 1e-13 * resistance_block(n, s).norm() * v.norm());
    }
  }
}
