// The ground series (docs/design/ground-fit.md, GND-xxx, DET-xxx): telemetry -> aligned epochs
// with every packet accounted for, files in time order, the datum conversion the board applies,
// and the inter-boresight detection against the simple scenario's known truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "attitude/attitude.hpp"
#include "codec/packets.hpp"
#include "core/simple_scenario.hpp"
#include "math/rotation.hpp"
#include "model/fourier.hpp"
#include "series/detect.hpp"
#include "series/ground_series.hpp"
#include "support/simple_recordings.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

using namespace lfe::test;

TEST_GROUP(GroundSeries){};

// GND-001: every packet is accounted for (received = accepted + rejected), damaged packets are
// rejected with the board's reason (a far-future time tag by the board's time window), and the
// epochs around them still form.
TEST(GroundSeries, AccountsEveryPacket) {
  const std::string dir = recordingDir();
  lfe::sim::SimpleScenario s = scenario(0.1, 0.0, 0.0, 1);
  lfe::sim::writeSimpleScenario(s, dir);
  std::vector<uint8_t> b = slurpBytes(dir + "/telemetry.bin");
  const std::vector<size_t> starts = packetStarts(b);
  int damaged = 0;
  for (size_t k = 100; k < starts.size(); k += 500, ++damaged) b[starts[k] + 20] ^= 0x5A;  // CRC fails
  const uint8_t junk[7] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  b.insert(b.begin() + static_cast<std::ptrdiff_t>(starts[3000]), junk, junk + 7);  // resynchronised
  // A head B sample with a valid CRC but a time tag a day ahead: the board's future check refuses
  // it (it must not block head B for the rest of the recording).
  lfe::StarSample wrong{};
  wrong.head = lfe::Head::B;
  wrong.t_s = s.t_start_s + 86400.0;
  wrong.q_j2000_from_sensor = lfe::WireQuat{1.0, 0.0, 0.0, 0.0};
  wrong.status = lfe::star_status::kAttitudeValid | lfe::star_status::kTracking;
  uint8_t pkt[64];
  const size_t pn = lfe::hal::encodeStarSample(wrong, pkt, sizeof pkt);
  b.insert(b.begin() + static_cast<std::ptrdiff_t>(starts[1500]), pkt, pkt + pn);
  spit(dir + "/telemetry.bin", b.data(), b.size());

  uint64_t epochs = 0, abc_after = 0;
  const double t_wrong = s.t_start_s + 0.6 * s.duration_s;  // well after the inserted packet
  const auto sum = lfe::sim::readGroundSeries(seriesOptions(dir), [&](const lfe::sim::GroundEpoch& e) {
    ++epochs;
    abc_after += e.t_s > t_wrong && e.head_mask == 7u;
  });
  CHECK_EQUAL(static_cast<uint64_t>(starts.size()) + 1u, sum.stream.packets_read);
  CHECK_EQUAL(1u, sum.counters.rejected[static_cast<int>(lfe::Source::HeadB)][static_cast<int>(lfe::Reject::OutOfRange)]);
  CHECK(abc_after > 0.3 * s.duration_s);
  CHECK_EQUAL(sum.stream.packets_read, sum.accepted() + sum.rejected());
  uint64_t bad_crc = 0;
  for (int src = 0; src < lfe::kSourceCount; ++src) bad_crc += sum.counters.rejected[src][static_cast<int>(lfe::Reject::BadCrc)];
  CHECK_EQUAL(static_cast<uint64_t>(damaged), bad_crc);
  CHECK_EQUAL(7u, sum.stream.bytes_skipped);
  CHECK_EQUAL(sum.stream.bytes_read, sum.stream.bytes_framed + sum.stream.bytes_skipped);
  CHECK(epochs >= static_cast<uint64_t>(s.duration_s) - 1);  // 1 Hz epochs over the recording
  removeDir(dir);
}

// GND-002: several files are processed in time order whatever order they are given in, and a
// recording split in two gives the same epochs as the whole.
TEST(GroundSeries, FilesInTimeOrder) {
  const std::string dir = recordingDir();
  lfe::sim::writeSimpleScenario(scenario(0.1, 1.0, 5.0, 2), dir);
  const std::vector<uint8_t> b = slurpBytes(dir + "/telemetry.bin");
  const size_t cut = packetStarts(b)[2001];
  spit(dir + "/part1.bin", b.data(), cut);
  spit(dir + "/part2.bin", b.data() + cut, b.size() - cut);
  std::vector<lfe::sim::GroundEpoch> whole, split;
  lfe::sim::GroundSeriesOptions o = seriesOptions(dir);
  lfe::sim::readGroundSeries(o, [&](const lfe::sim::GroundEpoch& e) { whole.push_back(e); });
  o.telemetry_paths = {dir + "/part2.bin", dir + "/part1.bin"};
  const auto sum = lfe::sim::readGroundSeries(o, [&](const lfe::sim::GroundEpoch& e) { split.push_back(e); });
  CHECK_EQUAL(dir + "/part1.bin", sum.files.front());
  CHECK_EQUAL(whole.size(), split.size());
  for (size_t i = 0; i < whole.size(); ++i) {
    CHECK_EQUAL(whole[i].t_s, split[i].t_s);
    CHECK_EQUAL(whole[i].datum_mask, split[i].datum_mask);
    CHECK_EQUAL(whole[i].iba_deviation_rad[2], split[i].iba_deviation_rad[2]);
  }
  removeDir(dir);
}

// GND-003: the datum conversion is the board's convention: the board's correction
// applyDatumCorrection(q_j2000_from_mode, angles) gives the reference datum back.
TEST(GroundSeries, DatumConversionIsWhatTheBoardApplies) {
  const std::string dir = recordingDir();
  lfe::sim::writeSimpleScenario(scenario(0.05, 0.0, 0.0, 3), dir);
  int checked = 0;
  lfe::sim::readGroundSeries(seriesOptions(dir), [&](const lfe::sim::GroundEpoch& e) {
    for (lfe::SetId id : kFitted) {
      double a[3];
      if (!lfe::sim::datumConversion(e, id, lfe::Pair::BC, a)) continue;
      const lfe::Quat back = lfe::math::applyDatumCorrection(e.q_j2000_from_datum[static_cast<int>(id)], a);
      CHECK(back.angularDistance(e.q_j2000_from_datum[static_cast<int>(lfe::Pair::BC)]) < 1e-12);
      ++checked;
    }
    double a[3];
    CHECK(!lfe::sim::datumConversion(e, lfe::SetId::BC, lfe::Pair::BC, a));  // the reference itself
  });
  CHECK(checked > 1000);
  removeDir(dir);
}

TEST_GROUP(Detect){};

// DET-001: the inter-boresight deviation of every pair reproduces the injected one, computed
// independently from the scenario's true head installations (angle of the deformed boresights
// minus the nominal angle, Eigen atan2), and the dominant period is one orbit.
TEST(Detect, ReproducesInjectedVariation) {
  const std::string dir = recordingDir();
  const lfe::sim::SimpleScenario s = scenario(3.0, 0.0, 0.0, 4);
  lfe::sim::writeSimpleScenario(s, dir);
  lfe::sim::DetectOptions o;
  o.series = seriesOptions(dir);
  o.out_dir = dir + "/det";
  o.plots = false;
  const lfe::sim::DetectResult r = lfe::sim::runDetect(o);

  auto angle = [](const lfe::Vec3& a, const lfe::Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); };
  std::ifstream csv(r.csv_path);
  std::string line;
  std::getline(csv, line);
  CHECK_EQUAL(std::string("t_gps_s,u_rad,heads,iba_dev_ab_arcsec,iba_dev_ac_arcsec,iba_dev_bc_arcsec"), line);
  double worst = 0.0, truth_min[3] = {1e9, 1e9, 1e9}, truth_max[3] = {-1e9, -1e9, -1e9};
  int rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string f[6];
    for (auto& x : f) std::getline(ss, x, ',');
    const double t = std::stod(f[0]);
    const double u = lfe::sim::orbitAt(s, t).u_rad;
    for (int p = 0; p < 3; ++p) {
      if (f[3 + p].empty()) continue;
      const int h1 = static_cast<int>(lfe::kPairFirst[p]), h2 = static_cast<int>(lfe::kPairSecond[p]);
      const double nominal = angle(lfe::math::boresightOf(lfe::math::toEigen(s.mission.compensator.q_body_from_sensor[h1])),
                                   lfe::math::boresightOf(lfe::math::toEigen(s.mission.compensator.q_body_from_sensor[h2])));
      const double deformed = angle(lfe::math::boresightOf(lfe::sim::headInstallationTrue(s, h1, u)),
                                    lfe::math::boresightOf(lfe::sim::headInstallationTrue(s, h2, u)));
      const double truth = (deformed - nominal) * kArcsecPerRad;
      worst = std::max(worst, std::fabs(std::stod(f[3 + p]) - truth));
      truth_min[p] = std::min(truth_min[p], truth), truth_max[p] = std::max(truth_max[p], truth);
    }
    ++rows;
  }
  std::printf("\nDET-001: %d rows, worst |detected - true| %.2e\"\n", rows, worst);
  CHECK(rows >= static_cast<int>(s.duration_s) - 1);
  CHECK(worst < 1e-4);
  for (int p = 0; p < 3; ++p) {
    DOUBLES_EQUAL(truth_min[p], r.pair[p].min_arcsec, 1e-4);
    DOUBLES_EQUAL(truth_max[p], r.pair[p].max_arcsec, 1e-4);
    CHECK(truth_max[p] - truth_min[p] > 20.0);  // the injected variation is tens of arcseconds
    DOUBLES_EQUAL(1.0, r.pair[p].period_orbits, 0.05);
  }
  DOUBLES_EQUAL(orbitPeriod(s), r.orbit_period_s, 0.5);
  removeDir(dir);
}
