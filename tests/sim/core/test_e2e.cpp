// End to end (docs/design/compensator.md, E2E-xxx): scenario writer -> recorded telemetry ->
// host replay through the on-board code -> camera attitude against the scenario's truth.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "attitude/attitude.hpp"
#include "core/compare.hpp"
#include "replay/replay.hpp"
#include "core/simple_scenario.hpp"
#include "math/rotation.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

std::string tempDir() {
  char tmpl[] = "/tmp/lfe-e2e-XXXXXX";
  const char* d = mkdtemp(tmpl);
  CHECK(d != nullptr);
  return d;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

lfe::sim::ReplaySummary replay(const std::string& dir, bool table, const std::string& out) {
  lfe::sim::ReplayOptions o;
  o.telemetry_path = dir + "/telemetry.bin";
  if (table) o.table_path = dir + "/table-true.bin";
  o.out_csv = out;
  o.mission = lfe::sim::loadMission(dir + "/mission.json");
  return lfe::sim::runReplay(o);
}

uint64_t accepted(const lfe::sim::ReplaySummary& s) {
  uint64_t n = 0;
  for (int src = 0; src < lfe::kSourceCount; ++src) {
    n += s.counters.accepted[src];
    for (int r = 1; r < lfe::kRejectCount; ++r) n += s.counters.rejected[src][r];
  }
  return n;
}

}  // namespace

TEST_GROUP(EndToEnd){};

// E2E-001: noiseless data, true coefficients in the table: camera attitude matches truth to
// <= 0.01 arcsec RMS. Without the table it is off by the injected LFE, epoch by epoch as the
// truth predicts (expected uncorrected frame: the fused pair frames of the true deformed heads).
TEST(EndToEnd, TrueTableRemovesLfe) {
  const std::string dir = tempDir();
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = 1200.0;
  lfe::sim::writeSimpleScenario(s, dir);

  const auto with = replay(dir, true, dir + "/with.csv");
  const auto r_with = lfe::sim::compareToTruth(dir + "/truth.csv", dir + "/with.csv");
  std::printf("\nE2E-001 with table: %llu epochs, RMS %.5f\" max %.5f\"\n",
              static_cast<unsigned long long>(r_with.valid), r_with.rms_arcsec, r_with.max_arcsec);
  CHECK(r_with.valid > 11000);
  CHECK(r_with.rms_arcsec <= 0.01);
  CHECK_EQUAL(with.packets_received, accepted(with));  // every packet accounted for

  replay(dir, false, dir + "/without.csv");
  const auto r_without = lfe::sim::compareToTruth(dir + "/truth.csv", dir + "/without.csv");
  // Expected uncorrected error from the truth functions alone, over one orbit of u.
  lfe::Vec3 b_nom[3];
  lfe::Quat q_nom[3];
  for (int h = 0; h < 3; ++h) {
    q_nom[h] = lfe::math::toEigen(s.mission.compensator.q_body_from_sensor[h]);
    b_nom[h] = lfe::math::boresightOf(q_nom[h]);
  }
  double sum2 = 0.0;
  int n = 0;
  for (double t = s.t_start_s + 1.0; t < s.t_start_s + s.duration_s - 1.0; t += 1.0) {
    const double u = lfe::sim::orbitAt(s, t).u_rad;
    lfe::Quat pf[3];
    for (int p = 0; p < 3; ++p) {
      const int h1 = static_cast<int>(lfe::kPairFirst[p]), h2 = static_cast<int>(lfe::kPairSecond[p]);
      lfe::PairGeometry g;
      lfe::makePairGeometry(b_nom[h1], b_nom[h2], g);
      lfe::PairAttitude pa;
      lfe::pairAttitude(lfe::math::boresightOf(lfe::sim::headInstallationTrue(s, h1, u)),
                        lfe::math::boresightOf(lfe::sim::headInstallationTrue(s, h2, u)), g, pa);
      pf[p] = pa.q_j2000_from_pair;
    }
    const double e = lfe::sim::cameraTrue(s, u).angularDistance(lfe::fuseAttitudes(pf, 3)) * 648000.0 / M_PI;
    sum2 += e * e;
    ++n;
  }
  const double expected_rms = std::sqrt(sum2 / n);
  std::printf("E2E-001 without table: RMS %.4f\" (truth predicts %.4f\")\n", r_without.rms_arcsec, expected_rms);
  CHECK(expected_rms > 10.0);
  DOUBLES_EQUAL(expected_rms, r_without.rms_arcsec, 0.02 * expected_rms);
}

// E2E-002: with head outages every mode occurs, and each is corrected to <= 0.01 arcsec RMS.
TEST(EndToEnd, EveryModeCorrected) {
  const std::string dir = tempDir();
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = 420.0;
  // A off 60-120 (BC), B off 120-180 (AC), C off 180-240 (AB), B+C off 240-300 (A),
  // A+C off 300-360 (B), A+B off 360-420 (C).
  s.outages = {{0, 60, 120}, {1, 120, 180}, {2, 180, 240}, {1, 240, 300}, {2, 240, 300},
               {0, 300, 360}, {2, 300, 360}, {0, 360, 420}, {1, 360, 420}};
  lfe::sim::writeSimpleScenario(s, dir);
  replay(dir, true, dir + "/with.csv");
  const auto r = lfe::sim::compareToTruth(dir + "/truth.csv", dir + "/with.csv");
  const char* names[8] = {"none", "A", "B", "AB", "C", "AC", "BC", "ABC"};
  for (int m = 1; m < 8; ++m) {
    std::printf("\nE2E-002 mode %-3s: %5llu epochs, RMS %.5f\"", names[m],
                static_cast<unsigned long long>(r.rows_by_mode[m]), r.rms_by_mode_arcsec[m]);
    CHECK(r.rows_by_mode[m] > 400);
    CHECK(r.rms_by_mode_arcsec[m] <= 0.01);
  }
  std::printf("\n");
  CHECK(r.max_arcsec <= 0.05);
}

// E2E-003: the scenario writer is deterministic: same scenario and seed, byte-identical output.
TEST(EndToEnd, WriterDeterministic) {
  const std::string a = tempDir(), b = tempDir();
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = 30.0;
  s.noise_cross_arcsec = 1.5;
  s.noise_roll_arcsec = 10.0;
  lfe::sim::writeSimpleScenario(s, a);
  lfe::sim::writeSimpleScenario(s, b);
  CHECK(slurp(a + "/telemetry.bin") == slurp(b + "/telemetry.bin"));
  CHECK(slurp(a + "/truth.csv") == slurp(b + "/truth.csv"));
  CHECK(slurp(a + "/table-true.bin") == slurp(b + "/table-true.bin"));
  CHECK(slurp(a + "/telemetry.bin").size() == 30u * 30u * 51u + 30u * 67u);
}

// E2E-004: a recording with a 100 s gap replays across it (the epochs jump, nothing is lost), and
// an arrival lag near the supported maximum still brackets every epoch with three heads.
TEST(EndToEnd, GapAndLag) {
  const std::string a = tempDir(), b = tempDir(), joined = tempDir();
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = 30.0;
  lfe::sim::writeSimpleScenario(s, a);
  s.t_start_s += 130.0;
  lfe::sim::writeSimpleScenario(s, b);
  {
    std::ofstream f(joined + "/telemetry.bin", std::ios::binary);
    f << slurp(a + "/telemetry.bin") << slurp(b + "/telemetry.bin");
  }
  lfe::sim::ReplayOptions o;
  o.telemetry_path = joined + "/telemetry.bin";
  o.table_path = a + "/table-true.bin";
  o.mission.replay_lag_s = 0.55;
  const auto sum = lfe::sim::runReplay(o);
  CHECK_EQUAL(2u * (30u * 30u + 30u), sum.packets_received);
  CHECK_EQUAL(sum.packets_received, accepted(sum));
  CHECK_EQUAL(sum.packets_received, sum.counters.accepted[0] + sum.counters.accepted[1] +
                                        sum.counters.accepted[2] + sum.counters.accepted[3]);
  CHECK_EQUAL(1u, sum.gaps_skipped);
  CHECK(sum.cycles < 700u);                       // ~600 cycles of data, not 1600
  CHECK(sum.counters.cycles_by_mode[7] >= 590u);  // ABC throughout, despite the 0.55 s lag
}

// E2E-005: a recording damaged at random (bit flips, inserted and deleted bytes, truncation)
// still replays to its end without a crash, and every packet and byte is accounted for:
// received = accepted + rejected, bytes read = framed + skipped.
TEST(EndToEnd, DamagedRecordingAccounted) {
  const std::string dir = tempDir();
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = 60.0;
  lfe::sim::writeSimpleScenario(s, dir);
  std::string bytes = slurp(dir + "/telemetry.bin");
  std::mt19937_64 rng(20261212);
  for (int i = 0; i < 300; ++i) {
    const size_t at = rng() % bytes.size();
    switch (rng() % 3) {
      case 0: bytes[at] = static_cast<char>(bytes[at] ^ (1 << (rng() % 8))); break;
      case 1: bytes.insert(at, 1, static_cast<char>(rng())); break;
      default: bytes.erase(at, 1); break;
    }
  }
  bytes.resize(bytes.size() - 17);  // a cut last packet
  {
    std::ofstream f(dir + "/damaged.bin", std::ios::binary);
    f << bytes;
  }
  lfe::sim::ReplayOptions o;
  o.telemetry_path = dir + "/damaged.bin";
  o.table_path = dir + "/table-true.bin";
  o.mission = lfe::sim::loadMission(dir + "/mission.json");
  const auto sum = lfe::sim::runReplay(o);
  std::printf("\nE2E-005 damaged: %llu packets framed, %llu bytes skipped, %llu accepted, %llu cycles\n",
              static_cast<unsigned long long>(sum.packets_received),
              static_cast<unsigned long long>(sum.stream.bytes_skipped),
              static_cast<unsigned long long>(sum.counters.accepted[0] + sum.counters.accepted[1] +
                                              sum.counters.accepted[2] + sum.counters.accepted[3]),
              static_cast<unsigned long long>(sum.cycles));
  CHECK_EQUAL(sum.packets_received, accepted(sum));
  CHECK_EQUAL(sum.stream.bytes_read, sum.stream.bytes_framed + sum.stream.bytes_skipped);
  CHECK_EQUAL(static_cast<uint64_t>(bytes.size()), sum.stream.bytes_read);
  CHECK(sum.packets_received > 1500u);  // most of the 1,860 packets survive 300 hits
  CHECK(sum.cycles > 550u && sum.cycles < 700u);
}
