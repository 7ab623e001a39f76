// examples/integrator: an integrator's program around the installed lfe libraries
// (docs/integrator-guide.md). Two boots of the on-board software over the example's links:
//   boot 1  the non-volatile store is empty, so there is no table (attitude TM flags no_table);
//           the ground uplinks a coefficient table (LOAD in two segments, VALIDATE, ACTIVATE),
//           the runner activates it at a cycle boundary and saves it to the store, and the
//           attitude is corrected from then on;
//   boot 2  the table comes back from the store at start: corrected from the first cycles.
// It checks what came down (an attitude TM every cycle and a diagnostics TM every second, the
// acknowledgements and events; the phase against the orbit's argument of latitude; the external
// correction against the table) and prints "integrator: OK", or "integrator: FAILED: <why>" lines
// and exits 1. Under qemu's semihosting the exit status does not reach the host: the last line is
// the verdict.
#include <cmath>
#include <cstdio>

#include "board_ports.hpp"
#include "ground_station.hpp"
#include "spacecraft.hpp"

namespace {

using integrator::Board;
using integrator::Downlink;

constexpr int kCycles = 200;                                    // 20 s of 10 Hz cycles per boot
constexpr double kPeriod_s = 1.0 / integrator::kHeadRate_hz;
constexpr double kBoot2Start_s = integrator::kStartGps_s + 60.0;  // the reboot, a minute later
constexpr uint16_t kCorrected = lfe::out_flags::kAttitudeValid | lfe::out_flags::kInternalCorrected |
                                lfe::out_flags::kExternalCorrected;
constexpr uint16_t kTrouble = lfe::out_flags::kNoTable | lfe::out_flags::kTableOutOfWindow |
                              lfe::out_flags::kModeUncalibrated | lfe::out_flags::kPhaseUnavailable |
                              lfe::out_flags::kExternalOutOfCoverage | lfe::out_flags::kIbaAlarm;

// Static, as on a board: the links and the store outlive a boot; each boot has its own software.
integrator::Links g_links;
integrator::RamNvStore g_nv;
integrator::Spacecraft g_spacecraft;
Board g_boot1(g_links, g_nv);
Board g_boot2(g_links, g_nv);
Downlink g_down1, g_down2;
uint8_t g_image[lfe::kMaxValidTableImageSize];
int g_failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::printf("integrator: FAILED: %s\n", what);
    ++g_failures;
  }
}

bool corrected(const lfe::hal::AttitudeTm& tm) {
  return (tm.flags & kCorrected) == kCorrected && (tm.flags & kTrouble) == 0 &&
         tm.table_id == integrator::kTableId && tm.mode == static_cast<uint8_t>(lfe::Mode::ABC);
}

// One boot's cycles: each period the sensors' samples arrive, the runner runs the cycle at an
// epoch one period behind (so every head's samples bracket it), the ground takes what came down.
void runCycles(Board& board, Downlink& down, double start_s) {
  for (int k = 0; k < kCycles; ++k) {
    const double now_s = start_s + k * kPeriod_s;
    g_spacecraft.sense(now_s - kPeriod_s, now_s, g_links);
    lfe::CycleOutput out{};
    board.runner.runCycle(now_s - kPeriod_s, out);
    integrator::receiveDownlink(g_links.downlink, down);
  }
  check(board.runner.counters().port_errors == 0 && board.runner.counters().tm_retry == 0 &&
            board.runner.counters().tm_errors == 0 && down.bad == 0,
        "port errors, TM retries or undecodable TM");
  check(down.attitude == kCycles, "not one attitude TM per cycle");
  check(down.diagnostics == kCycles / static_cast<int>(Board::kDiagnosticsEvery), "not one diagnostics TM per second");
}

// The first cycle from which every attitude TM is corrected by the table, -1 if none.
int correctedFrom(const Downlink& down) {
  int from = -1;
  for (int k = 0; k < down.attitude; ++k) {
    if (!corrected(down.att[k])) from = -1;
    else if (from < 0) from = k;
  }
  return from;
}

// The board's phase against the orbit's argument of latitude, and the external correction of
// each diagnostics TM against the table at that phase, over the corrected cycles. ext_err is in
// units of the model's error bound (docs/design/model.md MDL-004: the board forms the harmonics
// in binary32, (M + 2) 2^-24 of the axis's sum of |coefficients|, + 1e-12 rad): below 1 passes.
void checkPhaseAndCorrection(const Downlink& down, int from, const lfe::CoefficientTable& table,
                             double& phase_err, double& ext_err) {
  phase_err = 0.0;
  ext_err = 0.0;
  double bound[3];
  integrator::externalBound(table, bound);
  for (int k = from; k >= 0 && k < down.attitude; ++k) {
    const lfe::hal::AttitudeTm& tm = down.att[k];
    const double d = std::fabs(tm.phase_rad - g_spacecraft.argumentOfLatitude(tm.t_s));
    phase_err = std::fmax(phase_err, std::fmin(d, lfe::math::kTwoPi - d));
    const int i = k / static_cast<int>(Board::kDiagnosticsEvery);
    if (k % static_cast<int>(Board::kDiagnosticsEvery) != 0 || i >= down.diagnostics) continue;
    check(down.diag[i].t_s == tm.t_s, "diagnostics TM not of its cycle");
    double want[3];
    integrator::externalCorrection(table, tm.phase_rad, want);
    for (int axis = 0; axis < 3; ++axis) {
      ext_err = std::fmax(ext_err, std::fabs(down.diag[i].external_correction_rad[axis] - want[axis]) / bound[axis]);
    }
  }
  check(phase_err < 1e-9, "the board's phase is not the orbit's argument of latitude");
  check(ext_err < 1.0, "the external correction is not the table's");
}

}  // namespace

int main() {
  const lfe::CoefficientTable table = integrator::exampleTable();
  const size_t image_length = lfe::encodeTable(table, g_image, sizeof g_image);
  check(image_length > 0 && lfe::validateTable(g_image, image_length, nullptr) == lfe::TableStatus::Ok,
        "the example table does not encode to a valid image");

  // Boot 1: empty store, the table by telecommand.
  check(g_boot1.compensator.configure(g_spacecraft.compensatorConfig()) == lfe::ConfigStatus::Ok, "configure");
  const lfe::StoreHealth health1 = g_boot1.store.restore(g_boot1.service, g_boot1.compensator);
  check(health1 == lfe::StoreHealth::Empty, "boot 1: the store is not empty");
  g_boot1.runner.attachTableService(g_boot1.service, g_boot1.telecommands, &g_boot1.store);
  const int tcs = integrator::uplinkTable(g_image, image_length, integrator::kStartGps_s, g_links.uplink);
  check(tcs == 4, "the telecommands did not encode");
  runCycles(g_boot1, g_down1, integrator::kStartGps_s);
  check(g_down1.att[0].flags & lfe::out_flags::kNoTable, "boot 1: no no_table flag before the uplink");
  check(g_down1.acks == tcs && g_down1.acks_refused == 0, "boot 1: not every telecommand accepted");
  check(g_down1.activated && !g_down1.store_failed && g_nv.writes() > 0, "boot 1: table not activated and saved");
  const int from1 = correctedFrom(g_down1);
  check(from1 > 0, "boot 1: the attitude is not corrected after the activation");
  double phase1 = 0.0, ext1 = 0.0;
  checkPhaseAndCorrection(g_down1, from1, table, phase1, ext1);
  std::printf("integrator: boot 1: store empty; table %u uplinked (%d telecommands, %d refused), corrected from cycle %d\n",
              integrator::kTableId, g_down1.acks, g_down1.acks_refused, from1);
  std::printf("integrator: boot 1: %d attitude TM (mode %u), %d diagnostics TM, %d events; phase within %.1e rad of the orbit, "
              "external correction within %.2f of the model's error bound\n",
              g_down1.attitude, g_down1.att[kCycles - 1].mode, g_down1.diagnostics, g_down1.events, phase1, ext1);

  // Boot 2: the table from the store.
  check(g_boot2.compensator.configure(g_spacecraft.compensatorConfig()) == lfe::ConfigStatus::Ok, "configure");
  const lfe::StoreHealth health2 = g_boot2.store.restore(g_boot2.service, g_boot2.compensator);
  check(health2 == lfe::StoreHealth::Ok && g_boot2.compensator.hasTable(), "boot 2: the table was not restored");
  g_boot2.runner.attachTableService(g_boot2.service, g_boot2.telecommands, &g_boot2.store);
  runCycles(g_boot2, g_down2, kBoot2Start_s);
  const int from2 = correctedFrom(g_down2);
  check(from2 >= 0 && from2 <= 2, "boot 2: not corrected from the first cycles");
  double phase2 = 0.0, ext2 = 0.0;
  checkPhaseAndCorrection(g_down2, from2, table, phase2, ext2);
  std::printf("integrator: boot 2: table %u restored from the store, corrected from cycle %d; phase within %.1e rad, "
              "external correction within %.2f of the bound\n",
              g_boot2.compensator.table().table_id, from2, phase2, ext2);

  if (g_failures != 0) {
    std::printf("integrator: FAILED (%d checks)\n", g_failures);
    return 1;
  }
  std::printf("integrator: OK\n");
  return 0;
}
