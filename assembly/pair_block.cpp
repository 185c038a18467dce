#include "assembly/pair_block.hpp"

namespace stribeck {

namespace {
Mat3 cross_matrix(const Vec3& n) {  // [n]× v = n × v
  Mat3 m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}
}  // namespace

Matrix12 resistance_block(const Vec3& n, const LubricationScalars& s) {
  const Mat3 P = n * n.transpose();
  const Mat3 Q = Mat3::Identity() - P;
  const Mat3 N = -cross_matrix(n);  // N v = v × n
  const Mat3 A = s.xa * P + s.ya * Q;
  const double yb_ij = -s.yb_ii, yb_ji = -s.yb_jj;
  Matrix12 R;
  // Row blocks: force i, torque i, force j, torque j; column blocks: U_i, Ω_i, U_j, Ω_j.
  R.block<3, 3>(0, 0) = A;
  R.block<3, 3>(0, 3) = (s.yb_ii * N).transpose();
  R.block<3, 3>(3, 0) = s.yb_ii * N;
  R.block<3, 3>(3, 3) = s.yc_ii * Q;
  R.block<3, 3>(0, 6) = -A;
  R.block<3, 3>(0, 9) = (yb_ji * N).transpose();
  R.block<3, 3>(3, 6) = yb_ij * N;
  R.block<3, 3>(3, 9) = s.yc_ij * Q;
  R.block<6, 6>(6, 0) = R.block<6, 6>(0, 6).transpose();
  R.block<3, 3>(6, 6) = A;
  R.block<3, 3>(6, 9) = (s.yb_jj * N).transpose();
  R.block<3, 3>(9, 6) = s.yb_jj * N;
  R.block<3, 3>(9, 9) = s.yc_jj * Q;
  return R;
}

// The block's rows written out (docs/model.md §3): with Δ = U_i - U_j and A = X^A P + Y^A Q,
// F_i = AΔ + Y^B_ii n×Ω_i - Y^B_jj n×Ω_j = -F_j, T_i = Y^B_ii Δ×n + Y^C_ii QΩ_i + Y^C_ij QΩ_j,
// T_j = -Y^B_jj Δ×n + Y^C_ij QΩ_i + Y^C_jj QΩ_j.
Vector12 resistance_force(const Vec3& n, const LubricationScalars& s, const Vector12& v) {
  const Vec3 delta = v.segment<3>(0) - v.segment<3>(6);
  const Vec3 wi = v.segment<3>(3), wj = v.segment<3>(9);
  const double dn = n.dot(delta);
  const Vec3 a_delta = s.xa * dn * n + s.ya * (delta - dn * n);
  const Vec3 qwi = wi - n.dot(wi) * n, qwj = wj - n.dot(wj) * n;
  const Vec3 dxn = delta.cross(n);
  Vector12 f;
  f.segment<3>(0) = a_delta + s.yb_ii * n.cross(wi) - s.yb_jj * n.cross(wj);
  f.segment<3>(3) = s.yb_ii * dxn + s.yc_ii * qwi + s.yc_ij * qwj;
  f.segment<3>(6) = -f.segment<3>(0);
  f.segment<3>(9) = -s.yb_jj * dxn + s.yc_ij * qwi + s.yc_jj * qwj;
  return f;
}

Vector12 normal_operator(const Vec3& n) {
  Vector12 b = Vector12::Zero();
  b.segment<3>(0) = -n;
  b.segment<3>(6) = n;
  return b;
}

Matrix3x12 tangential_operator(const Vec3& n, double ai, double aj) {
  const Mat3 Q = Mat3::Identity() - n * n.transpose();
  const Mat3 X = cross_matrix(n);
  Matrix3x12 S;
  S.block<3, 3>(0, 0) = -Q;
  S.block<3, 3>(0, 3) = ai * Q * X;
  S.block<3, 3>(0, 6) = Q;
  S.block<3, 3>(0, 9) = aj * Q * X;
  return S;
}

Vector12 strain_velocity(const Vec3& n, double ai, double aj, double shear_rate) {
  Vector12 v = Vector12::Zero();
  const Vec3 r = (ai + aj) * n;
  v.segment<3>(6) = 0.5 * shear_rate * Vec3(r.y(), r.x(), 0.0);
  return v;
}

Vector12 affine_velocity(const Vec3& d, double shear_rate) {
  Vector12 v = Vector12::Zero();
  const Vec3 omega(0, 0, -0.5 * shear_rate);
  v.segment<3>(3) = omega;
  v.segment<3>(6) = Vec3(shear_rate * d.y(), 0, 0);
  v.segment<3>(9) = omega;
  return v;
}

Vector12 generalised_force(const PairGeometry& g, double normal_force, const Vec3& ft) {
  Vector12 f = Vector12::Zero();
  f.segment<3>(0) = -normal_force * g.n + ft;
  f.segment<3>(3) = g.ai * g.n.cross(ft);
  f.segment<3>(6) = normal_force * g.n - ft;
  f.segment<3>(9) = g.aj * g.n.cross(ft);
  return f;
}

PairKinematics pair_kinematics(const PairGeometry& g, const Vector12& v) {
  PairKinematics k;
  k.normal = normal_operator(g.n).dot(v);
  k.tangential = tangential_operator(g.n, g.ai, g.aj) * v;
  return k;
}

}  // namespace stribeck
