#include "attitude/attitude.hpp"

#include <cmath>

#include "math/trig.hpp"
#include "common/portability.hpp"

namespace lfe {

using detail::Basis;
using detail::makeBasis;
using detail::quatOfBasis;

bool makePairGeometry(const Vec3& b1_body, const Vec3& b2_body, PairGeometry& out) {
  Basis b;
  if (!makeBasis(b1_body.normalized(), b2_body.normalized(), b)) {
    return false;
  }
  out.q_basis_from_body = quatOfBasis(b).normalized().conjugate();
  out.sum_norm = b.sum_norm;
  out.diff_norm = b.diff_norm;
  out.nominal_angle_rad = 2.0 * math::arcTan2(b.diff_norm, b.sum_norm);
  return true;
}

Quat alignedSum(const Quat* q, int n) {
  if (n <= 0) {
    return Quat::Identity();
  }
  const Quat& first = q[0];
  Quat sum = first;
  for (int i = 1; i < n && i < 8; ++i) {
    const double dot = first.coeffs().dot(q[i].coeffs());
    if (dot < 0.0) {
      sum.coeffs() -= q[i].coeffs();
    } else {
      sum.coeffs() += q[i].coeffs();
    }
  }
  return sum;
}

}  // namespace lfe
