// Least-squares Fourier fit of datum-conversion series (seed eq. 2-3, with the constant term of
// BRIEF "Model"): per axis y_i = a0 + sum_{n=1..M} (a_n cos(n u_i) + b_n sin(n u_i)) + v_i.
//
// The normal matrix of this design needs only the sums of cos(k u_i) and sin(k u_i) for
// k <= 2M (products of harmonics are harmonics of the sum and difference orders), and the
// right-hand side the sums of y cos(n u), y sin(n u) for n <= M: one pass over the data with one
// sin/cos per sample (fsw's kernel) and the angle-addition recurrence. The (2M+1)-square system is
// solved by a Cholesky factorisation; its conditioning is reported, never hidden.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace lfe::sim {

struct FourierFitResult {
  int harmonics = 0;
  size_t samples = 0;
  // Per axis: [a0, a1, b1, a2, b2, ..., aM, bM], in the unit of y.
  std::array<std::vector<double>, 3> coefficients;
  std::array<std::vector<double>, 3> sigma;   // 1-sigma of each coefficient: sqrt(diag(s^2 N^-1))
  std::array<double, 3> residual_rms{};       // sqrt(RSS / n)
  double condition = 0.0;                     // of the normal matrix N (max/min eigenvalue)
  bool solved = false;                        // false: N not positive definite (phase too sparse)
};

// u_rad[i], and y[axis][i] for axis 0..2. Requires n > 2M + 1 for the covariance.
// residual_pass: compute the residuals exactly in a second pass (default). Without it RSS comes
// from y'y - x'N x, which loses digits to cancellation (fine for timing the solution alone).
FourierFitResult fitFourier(const double* u_rad, const std::array<const double*, 3>& y, size_t n,
                            int harmonics, bool residual_pass = true);

}  // namespace lfe::sim
