// Fourier model evaluation (docs/design/model.md). Plain loops over fixed arrays: the model is
// evaluated for up to three datum sets per cycle, so it is kept free of Eigen and of branches
// inside the sums.
#include "model/fourier.hpp"

#include "math/trig.hpp"

#include "common/poison.hpp"

namespace lfe {
namespace {

int clampHarmonics(int m) {
  if (m < 0) {
    return 0;
  }
  return m > kMaxHarmonics ? kMaxHarmonics : m;
}

}  // namespace

void computeHarmonics(double u_rad, int m, Harmonics& h) {
  h.m = clampHarmonics(m);
  for (int n = h.m; n < kMaxHarmonics; ++n) {
    h.cos_nu[n] = 0.0;
    h.sin_nu[n] = 0.0;
  }
  if (h.m == 0) {
    return;  // the model is a constant: no sinCos needed
  }
  double s1 = 0.0;
  double c1 = 0.0;
  math::sinCos(u_rad, s1, c1);
  h.cos_nu[0] = c1;
  h.sin_nu[0] = s1;
  // Angle addition: e^{i(n+1)u} = e^{inu} e^{iu}, a rotation by u per step. Each step adds at most
  // a few ulp and does not amplify earlier errors (|e^{iu}| = 1), so the error grows linearly in
  // n. The Chebyshev form cos((n+1)u) = 2 cos u cos nu - cos((n-1)u) is cheaper but carries a
  // rounding from step j into step n with the factor sin((n-j)u)/sin(u), up to n - j, so its error
  // grows as n^2: not used.
  double c_n = c1;  // kept in locals: the stores cannot alias them
  double s_n = s1;
  for (int n = 1; n < h.m; ++n) {
    const double c_next = c_n * c1 - s_n * s1;
    s_n = s_n * c1 + c_n * s1;
    c_n = c_next;
    h.cos_nu[n] = c_n;
    h.sin_nu[n] = s_n;
  }
}

void loadModel(const DatumSet& set, int m, FourierModel& out) {
  out.m = clampHarmonics(m);
  for (int axis = 0; axis < kAxisCount; ++axis) {
    const AxisCoefficients& in = set.axis[axis];
    out.a0_rad[axis] = in.a0_arcsec * kRadPerArcsec;
    for (int n = 0; n < kMaxHarmonics; ++n) {
      const bool used = n < out.m;
      out.a_rad[axis][n] = used ? in.a_arcsec[n] * kRadPerArcsec : 0.0;
      out.b_rad[axis][n] = used ? in.b_arcsec[n] * kRadPerArcsec : 0.0;
    }
  }
}

void evaluateModel(const FourierModel& model, const Harmonics& h, double angles_rad[kAxisCount]) {
  static_assert(kAxisCount == 3, "one running sum per axis below");
  const int m = clampHarmonics(model.m < h.m ? model.m : h.m);
  // Harmonic-major: each cos(n u), sin(n u) is loaded once for the three axes, and the three sums
  // stay in registers (written out, as -O2 does not unroll an inner axis loop). Every axis is still
  // summed in the order a0, n = 1, 2, ..., M.
  double yaw_rad = model.a0_rad[0];
  double roll_rad = model.a0_rad[1];
  double pitch_rad = model.a0_rad[2];
  for (int n = 0; n < m; ++n) {
    const double c = h.cos_nu[n];
    const double s = h.sin_nu[n];
    yaw_rad += model.a_rad[0][n] * c + model.b_rad[0][n] * s;
    roll_rad += model.a_rad[1][n] * c + model.b_rad[1][n] * s;
    pitch_rad += model.a_rad[2][n] * c + model.b_rad[2][n] * s;
  }
  angles_rad[0] = yaw_rad;
  angles_rad[1] = roll_rad;
  angles_rad[2] = pitch_rad;
}

}  // namespace lfe
