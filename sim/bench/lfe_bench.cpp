// lfe-bench: benchmarks of the on-board code.
//   lfe-bench step N   N compensator cycles in three-head mode, M = 8, internal and external
//                      corrections, every check on, over decoded inputs prepared before the loop:
//                      per cycle three samples are ingested and the epoch lies half-way between
//                      samples, so every head is interpolated.
// Instruction counts: run under `valgrind --tool=callgrind` for two N and take the difference
// quotient (the preparation is the same for every N, so it cancels).
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "compensator/compensator.hpp"
#include "core/fourier_fit.hpp"
#include "core/simple_scenario.hpp"
#include "math/rotation.hpp"
#include "math/trig.hpp"
#include "table/table.hpp"

namespace {

struct PreparedCycle {
  lfe::StarSample star[3];
  bool has_gps;
  lfe::GpsFix gps;
};

constexpr int kPrepared = 1000;  // 100 s of inputs, replayed in blocks shifted in time

std::vector<PreparedCycle> prepare(const lfe::sim::SimpleScenario& s) {
  std::vector<PreparedCycle> v(kPrepared);
  const double period = s.mission.cycle_period_s;
  for (int i = 0; i < kPrepared; ++i) {
    PreparedCycle& c = v[static_cast<size_t>(i)];
    const double t = s.t_start_s + i * period;
    const lfe::sim::OrbitState o = lfe::sim::orbitAt(s, t);
    for (int h = 0; h < 3; ++h) {
      lfe::Quat q = lfe::sim::bodyAttitude(o) * lfe::sim::headInstallationTrue(s, h, o.u_rad);
      q.normalize();
      c.star[h] = lfe::StarSample{static_cast<lfe::Head>(h), 0, t, lfe::math::toWire(q),
                                  lfe::star_status::kAttitudeValid | lfe::star_status::kTracking, 12};
    }
    c.has_gps = (i % 10) == 0;
    c.gps = lfe::GpsFix{};
    c.gps.t_s = t;
    for (int k = 0; k < 3; ++k) {
      c.gps.r_ecef_m[k] = o.r_ecef_m[k];
      c.gps.v_ecef_m_s[k] = o.v_ecef_m_s[k];
    }
    c.gps.status = lfe::gps_status::kFixValid;
    c.gps.sats_used = 9;
  }
  return v;
}

int step(long n) {
  const lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  const std::vector<PreparedCycle> inputs = prepare(s);
  uint8_t img[lfe::kMaxTableImageSize];
  lfe::CoefficientTable table = lfe::sim::trueTable(s, 1);
  table.valid_until_gps_s = 0xFFFFFFF0u;  // long runs stay inside the window
  const size_t len = lfe::encodeTable(table, img, sizeof img);

  static lfe::Compensator comp;  // static: as on board (no stack-hungry object)
  if (comp.configure(s.mission.compensator) != lfe::ConfigStatus::Ok ||
      comp.installTable(img, len) != lfe::TableStatus::Ok) {
    std::fprintf(stderr, "lfe-bench: setup failed\n");
    return 1;
  }
  const double block_s = kPrepared * s.mission.cycle_period_s;
  std::vector<PreparedCycle> work = inputs;  // advanced in place by one block after each pass
  uint64_t checksum = 0;
  uint32_t bad = 0;
  lfe::CycleOutput out{};
  const uint16_t want = lfe::out_flags::kAttitudeValid | lfe::out_flags::kInternalCorrected |
                        lfe::out_flags::kExternalCorrected;
  const double half_period = 0.5 * s.mission.cycle_period_s;
  const auto t0 = std::chrono::steady_clock::now();
  size_t k = 0;
  for (long i = 0; i < n; ++i) {
    PreparedCycle& c = work[k];
    (void)comp.ingestStar(c.star[0]);
    (void)comp.ingestStar(c.star[1]);
    (void)comp.ingestStar(c.star[2]);
    if (c.has_gps) {
      (void)comp.ingestGps(c.gps);
    }
    // Epoch half-way between samples: every head is interpolated, as in flight.
    comp.step(c.star[0].t_s - half_period, out);
    uint64_t bits;
    std::memcpy(&bits, &out.q_j2000_from_cam.x, sizeof bits);
    checksum = (checksum * 1099511628211ull) ^ bits;
    bad += i > 0 && ((out.flags & want) != want || out.mode != lfe::Mode::ABC);  // cycle 0 has no earlier sample
    if (++k == work.size()) {  // next pass over the prepared inputs, one block later in time
      k = 0;
      for (size_t j = 0; j < work.size(); ++j) {
        const double base = static_cast<double>((i + 1) / kPrepared) * block_s;
        for (int h = 0; h < 3; ++h) work[j].star[h].t_s = inputs[j].star[h].t_s + base;
        work[j].gps.t_s = inputs[j].gps.t_s + base;
      }
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
  std::printf("cycles=%ld checksum=%016" PRIx64 " not_fully_corrected=%u ns_per_cycle=%.1f\n", n, checksum,
              static_cast<unsigned>(bad), n > 0 ? ns / static_cast<double>(n) : 0.0);
  return bad == 0 ? 0 : 2;
}

// N samples over 50 orbits of u, three axes, constant + M harmonics with known coefficients (seed
// magnitudes, arcsec) and 1.5" noise, made in process; times the fit alone (coefficients; the
// residual pass is skipped). max_coef_error = max |fitted - generating coefficient| (noise-limited).
// With --dump DIR the data and the fitted coefficients are written for sim/scripts/fit_numpy.py,
// which fits the same design with numpy.linalg.lstsq and compares.
int fit(long n, int m, const std::string& dump) {
  std::mt19937_64 rng(2017);
  std::uniform_real_distribution<double> coef(-20.0, 20.0), phase(0.0, 100.0 * lfe::math::kPi);
  std::normal_distribution<double> noise(0.0, 1.5);
  const size_t count = static_cast<size_t>(n);
  std::vector<double> truth(3 * static_cast<size_t>(2 * m + 1));
  for (double& c : truth) c = coef(rng);
  std::vector<double> u(count), y(3 * count);
  for (size_t i = 0; i < count; ++i) {
    u[i] = phase(rng);
    for (size_t a = 0; a < 3; ++a) {
      const double* t = &truth[a * static_cast<size_t>(2 * m + 1)];
      double v = t[0];
      for (int k = 1; k <= m; ++k) v += t[2 * k - 1] * std::cos(k * u[i]) + t[2 * k] * std::sin(k * u[i]);
      y[a * count + i] = v + noise(rng);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const lfe::sim::FourierFitResult r =
      lfe::sim::fitFourier(u.data(), {&y[0], &y[count], &y[2 * count]}, count, m, /*residual_pass=*/false);
  const auto t1 = std::chrono::steady_clock::now();
  if (!r.solved) {
    std::fprintf(stderr, "lfe-bench: fit not solvable (condition %g)\n", r.condition);
    return 1;
  }
  double max_err = 0.0;
  for (size_t a = 0; a < 3; ++a) {
    for (size_t j = 0; j < r.coefficients[a].size(); ++j) {
      max_err = std::fmax(max_err, std::fabs(r.coefficients[a][j] - truth[a * static_cast<size_t>(2 * m + 1) + j]));
    }
  }
  std::printf("fit_seconds=%.6f max_coef_error=%.3e\n", std::chrono::duration<double>(t1 - t0).count(), max_err);
  std::fprintf(stderr, "fit: %ld samples, M = %d, condition %.3g, residual rms %.3f %.3f %.3f\n", n, m,
               r.condition, r.residual_rms[0], r.residual_rms[1], r.residual_rms[2]);
  if (!dump.empty()) {
    std::ofstream(dump + "/u.f64", std::ios::binary).write(reinterpret_cast<const char*>(u.data()),
                                                           static_cast<std::streamsize>(u.size() * 8));
    std::ofstream(dump + "/y.f64", std::ios::binary).write(reinterpret_cast<const char*>(y.data()),
                                                           static_cast<std::streamsize>(y.size() * 8));
    std::ofstream cf(dump + "/coef.f64", std::ios::binary);
    for (size_t a = 0; a < 3; ++a) {
      cf.write(reinterpret_cast<const char*>(r.coefficients[a].data()),
               static_cast<std::streamsize>(r.coefficients[a].size() * 8));
    }
    if (!cf) {
      std::fprintf(stderr, "lfe-bench: cannot write to '%s'\n", dump.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lfe-bench: benchmarks of the on-board code"};
  app.require_subcommand(1);
  auto* st = app.add_subcommand("step", "N compensator cycles: three heads, M = 8, both corrections");
  long n = 0;
  st->add_option("N", n, "number of cycles")->required()->check(CLI::NonNegativeNumber);
  auto* ft = app.add_subcommand("fit", "least-squares Fourier fit of N samples, 3 axes, constant + M harmonics");
  long fit_n = 0;
  int fit_m = 0;
  std::string dump;
  ft->add_option("N", fit_n, "samples")->required()->check(CLI::PositiveNumber);
  ft->add_option("M", fit_m, "harmonics")->required()->check(CLI::Range(0, 32));
  ft->add_option("--dump", dump, "write u.f64, y.f64, coef.f64 here (for sim/scripts/fit_numpy.py)")->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);
  if (st->parsed()) return step(n);
  if (ft->parsed()) return fit(fit_n, fit_m, dump);
  return 0;
}
