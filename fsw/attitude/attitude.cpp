#include "attitude/attitude.hpp"

#include <cmath>

#include "math/trig.hpp"
#include "common/poison.hpp"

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
  const double bw = out.q_basis_from_body.w(), bx = out.q_basis_from_body.x();
  const double by = out.q_basis_from_body.y(), bz = out.q_basis_from_body.z();
  const detail::Lanes2 lanes[8] = {{bw, bx}, {-bx, bw}, {-by, bz}, {-bz, -by},
                                   {by, bz}, {-bz, by}, {bw, -bx}, {bx, bw}};
  for (int i = 0; i < 8; ++i) {
    out.basis_lanes[i] = lanes[i];
  }
  out.sum_norm = b.sum_norm;
  out.diff_norm = b.diff_norm;
  out.nominal_angle_rad = 2.0 * math::arcTan2(b.diff_norm, b.sum_norm);
  return true;
}

}  // namespace lfe
