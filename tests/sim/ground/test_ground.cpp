// Ground calibration chain (docs/design/ground-fit.md, GND-xxx, DET-xxx, INT-xxx): telemetry ->
// aligned epochs -> inter-boresight detection and the internal datum fit, checked against the
// simple scenario's known truth and through the board's own code (Compensator via the replay).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "attitude/attitude.hpp"
#include "codec/packets.hpp"
#include "core/compare.hpp"
#include "series/detect.hpp"
#include "series/ground_series.hpp"
#include "fit/internal_fit.hpp"
#include "replay/replay.hpp"
#include "core/simple_scenario.hpp"
#include "math/rotation.hpp"
#include "model/fourier.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

constexpr double kArcsecPerRad = 648000.0 / M_PI;

std::string tempDir() {
  char tmpl[] = "/tmp/lfe-ground-XXXXXX";
  const char* d = mkdtemp(tmpl);
  CHECK(d != nullptr);
  return d;
}

void removeDir(const std::string& dir) {
  const std::string cmd = "rm -rf '" + dir + "'";
  CHECK_EQUAL(0, std::system(cmd.c_str()));
}

std::vector<uint8_t> slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void spit(const std::string& path, const uint8_t* p, size_t n) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
  CHECK(f.good());
}

double orbitPeriod(const lfe::sim::SimpleScenario& s) {
  const double a = 6378137.0 + s.altitude_m;
  return 2.0 * M_PI * std::sqrt(a * a * a / 3.986004418e14);
}

// The default deformation over `orbits` whole orbits, heads at 4 Hz and the board's cycle (the
// truth's grid) at 2 Hz: fast to write, read and replay.
lfe::sim::SimpleScenario scenario(double orbits, double noise_cross, double noise_roll, uint64_t seed) {
  lfe::sim::SimpleScenario s = lfe::sim::defaultSimpleScenario();
  s.duration_s = std::floor(orbits * orbitPeriod(s));
  s.head_rate_hz = 4.0;
  s.mission.cycle_period_s = 0.5;
  s.noise_cross_arcsec = noise_cross;
  s.noise_roll_arcsec = noise_roll;
  s.seed = seed;
  return s;
}

lfe::sim::GroundSeriesOptions seriesOptions(const std::string& dir) {
  lfe::sim::GroundSeriesOptions o;
  o.telemetry_paths = {dir + "/telemetry.bin"};
  o.mission = lfe::sim::loadMission(dir + "/mission.json");
  return o;
}

// Packet boundaries of a recording (every packet's length from its primary header).
std::vector<size_t> packetStarts(const std::vector<uint8_t>& b) {
  std::vector<size_t> starts;
  for (size_t i = 0; i + 6 <= b.size(); i += ((static_cast<size_t>(b[i + 4]) << 8) | b[i + 5]) + 7u) {
    starts.push_back(i);
  }
  return starts;
}

struct Fitted {
  lfe::sim::InternalSeries series;
  lfe::sim::GroundSeriesSummary summary;
  lfe::sim::InternalFitResult fit;
};

Fitted fitScenario(const std::string& dir, const lfe::sim::InternalFitOptions& o) {
  Fitted f;
  f.series = lfe::sim::collectInternalSeries(seriesOptions(dir), o.reference, f.summary);
  f.fit = lfe::sim::fitInternal(f.series, o);
  return f;
}

const lfe::sim::SetFit& setFit(const lfe::sim::InternalFitResult& r, lfe::SetId id) {
  for (const auto& f : r.sets) {
    if (f.id == id) return f;
  }
  FAIL("set missing");
  return r.sets.front();
}

// True coefficient [arcsec] of set/axis, index j in [a0, a1, b1, ...] order (trueTable, M = 8).
double trueCoefficient(const lfe::CoefficientTable& t, lfe::SetId id, int axis, int j) {
  const lfe::AxisCoefficients& c = t.sets[static_cast<int>(id)].axis[axis];
  if (j == 0) return c.a0_arcsec;
  return (j % 2 == 1) ? c.a_arcsec[(j - 1) / 2] : c.b_arcsec[j / 2 - 1];
}

const lfe::SetId kFitted[] = {lfe::SetId::AB, lfe::SetId::AC, lfe::SetId::A, lfe::SetId::B, lfe::SetId::C};

// Table image of the fitted internal model plus the truth's external set (the camera's own fit
// is another tool), as lfe-ground table build makes it, written to path.
void writeTable(const lfe::CoefficientTable& internal, const lfe::CoefficientTable& truth,
                const lfe::sim::SimpleScenario& s, const std::string& path) {
  lfe::CoefficientTable t = internal;
  t.table_id = 7;
  t.valid_from_gps_s = static_cast<uint32_t>(s.t_start_s - 10.0);
  t.valid_until_gps_s = static_cast<uint32_t>(s.t_start_s + s.duration_s + 10.0);
  t.created_gps_s = t.valid_from_gps_s;
  // The external set in the model's M (the truth's higher harmonics are 0 in the simple scenario).
  t.sets[static_cast<int>(lfe::SetId::Ext)] = truth.sets[static_cast<int>(lfe::SetId::Ext)];
  t.set_mask = static_cast<uint8_t>(t.set_mask | lfe::setBit(lfe::SetId::Ext));
  uint8_t img[lfe::kMaxTableImageSize];
  const size_t n = lfe::encodeTable(t, img, sizeof img);
  CHECK(n > 0);
  lfe::CoefficientTable check{};
  CHECK(lfe::decodeTable(img, n, check) == lfe::TableStatus::Ok);  // the board accepts it
  spit(path, img, n);
}

lfe::sim::CompareResult replayAgainstTruth(const std::string& dir, const std::string& table) {
  lfe::sim::ReplayOptions o;
  o.telemetry_path = dir + "/telemetry.bin";
  o.table_path = table;
  o.out_csv = dir + "/replay.csv";
  o.mission = lfe::sim::loadMission(dir + "/mission.json");
  lfe::sim::runReplay(o);
  return lfe::sim::compareToTruth(dir + "/truth.csv", dir + "/replay.csv");
}

}  // namespace

TEST_GROUP(GroundSeries){};

// GND-001: every packet is accounted for (received = accepted + rejected), damaged packets are
// rejected with the board's reason (a far-future time tag by the board's time window), and the
// epochs around them still form.
TEST(GroundSeries, AccountsEveryPacket) {
  const std::string dir = tempDir();
  lfe::sim::SimpleScenario s = scenario(0.1, 0.0, 0.0, 1);
  lfe::sim::writeSimpleScenario(s, dir);
  std::vector<uint8_t> b = slurp(dir + "/telemetry.bin");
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
  const std::string dir = tempDir();
  lfe::sim::writeSimpleScenario(scenario(0.1, 1.0, 5.0, 2), dir);
  const std::vector<uint8_t> b = slurp(dir + "/telemetry.bin");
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
  const std::string dir = tempDir();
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
  const std::string dir = tempDir();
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

TEST_GROUP(InternalFit){};

// INT-001: noiseless whole orbits: the fit gives back the truth's own coefficients (model-true,
// M = 8) for every mode set; and with M selected, M = kLfeHarmonics and the first harmonics agree.
TEST(InternalFit, NoiselessRecoversTrueModel) {
  const std::string dir = tempDir();
  const lfe::sim::SimpleScenario s = scenario(3.0, 0.0, 0.0, 5);
  lfe::sim::writeSimpleScenario(s, dir);
  const lfe::CoefficientTable truth = lfe::sim::trueTable(s, 1);
  lfe::sim::InternalFitOptions o;
  o.forced_harmonics = 8;
  const Fitted f8 = fitScenario(dir, o);
  double worst = 0.0;
  for (lfe::SetId id : kFitted) {
    const lfe::sim::SetFit& sf = setFit(f8.fit, id);
    CHECK(sf.fitted);
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < 17; ++j) worst = std::max(worst, std::fabs(sf.axis[a].coefficients[j] - trueCoefficient(truth, id, a, j)));
    }
  }
  o.forced_harmonics = -1;
  const Fitted fs = fitScenario(dir, o);
  double worst_sel = 0.0;
  for (lfe::SetId id : kFitted) {
    const lfe::sim::SetFit& sf = setFit(fs.fit, id);
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < 5; ++j) worst_sel = std::max(worst_sel, std::fabs(sf.axis[a].coefficients[j] - trueCoefficient(truth, id, a, j)));
    }
  }
  std::printf("\nINT-001: M = 8 worst |fit - true| %.2e\"; selected M = %d, worst %.2e\"\n", worst, fs.fit.harmonics, worst_sel);
  CHECK(worst < 1e-3);
  CHECK_EQUAL(lfe::sim::kLfeHarmonics, fs.fit.harmonics);
  CHECK(worst_sel < 2e-3);
  removeDir(dir);
}

// INT-002 (with noise, coefficients within their reported covariance), INT-003 (injected
// outliers removed, the fit unchanged by them), INT-004 (M selection picks the injected
// harmonic count on held-out orbits).
TEST(InternalFit, NoisyFitWithinCovarianceOutliersRemovedMSelected) {
  const std::string dir = tempDir();
  const lfe::sim::SimpleScenario s = scenario(3.0, 1.5, 10.0, 6);
  lfe::sim::writeSimpleScenario(s, dir);
  const lfe::CoefficientTable truth = lfe::sim::trueTable(s, 1);
  lfe::sim::InternalFitOptions o;
  Fitted f = fitScenario(dir, o);
  CHECK(f.fit.selected);
  CHECK_EQUAL(lfe::sim::kLfeHarmonics, f.fit.harmonics);  // INT-004
  int n = 0, within4 = 0;
  double worst_sigmas = 0.0;
  for (lfe::SetId id : kFitted) {
    const lfe::sim::SetFit& sf = setFit(f.fit, id);
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < 5; ++j) {
        const double z = std::fabs(sf.axis[a].coefficients[j] - trueCoefficient(truth, id, a, j)) / sf.axis[a].sigma[j];
        worst_sigmas = std::max(worst_sigmas, z);
        within4 += z < 4.0;
        ++n;
      }
    }
  }
  std::printf("\nINT-002: %d of %d coefficients within 4 sigma, worst %.2f sigma\n", within4, n, worst_sigmas);
  CHECK(within4 >= n - 1);
  CHECK(worst_sigmas < 6.0);

  // INT-003: gross outliers (100-300") on one sample in 97 of AB, on a rotating axis.
  lfe::sim::InternalSeries bad = f.series;
  lfe::sim::SetSeries& ab = bad[static_cast<int>(lfe::SetId::AB)];
  uint64_t injected = 0;
  for (size_t i = 50; i < ab.u_rad.size(); i += 97, ++injected) {
    ab.y_arcsec[injected % 3][i] += (injected % 2 ? -1.0 : 1.0) * (100.0 + static_cast<double>(injected % 200));
  }
  const lfe::sim::InternalFitResult rb = lfe::sim::fitInternal(bad, o);
  const lfe::sim::SetFit& clean = setFit(f.fit, lfe::SetId::AB);
  const lfe::sim::SetFit& dirty = setFit(rb, lfe::SetId::AB);
  std::printf("INT-003: injected %llu outliers into AB: rejected %llu (clean data: %llu)\n",
              static_cast<unsigned long long>(injected), static_cast<unsigned long long>(dirty.rejected),
              static_cast<unsigned long long>(clean.rejected));
  CHECK(dirty.rejected >= injected);
  CHECK(dirty.rejected <= injected + clean.rejected + 5);
  CHECK_EQUAL(lfe::sim::kLfeHarmonics, rb.harmonics);
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < 5; ++j) {
      CHECK(std::fabs(dirty.axis[a].coefficients[j] - clean.axis[a].coefficients[j]) < 0.5 * clean.axis[a].sigma[j]);
    }
  }
  removeDir(dir);
}

// INT-005: end to end through the board: the fitted table (plus the true external set) applied
// by the Compensator in the replay brings the camera attitude to the truth: noiseless to
// < 0.01" (M forced 8), and with noise as close as the truth's own table does (one orbit each,
// M forced: the selection has its own test).
TEST(InternalFit, BoardAppliesFittedModel) {
  const std::string dir = tempDir();
  lfe::sim::SimpleScenario s = scenario(1.0, 0.0, 0.0, 7);
  s.outages = {{0, 600, 1200}, {1, 2000, 2600}, {2, 4000, 4600}};  // every two-head mode too
  lfe::sim::writeSimpleScenario(s, dir);
  const lfe::CoefficientTable truth = lfe::sim::trueTable(s, 1);
  lfe::sim::InternalFitOptions o;
  o.forced_harmonics = 8;
  const Fitted f = fitScenario(dir, o);
  writeTable(f.fit.model, truth, s, dir + "/fitted.bin");
  const auto with = replayAgainstTruth(dir, dir + "/fitted.bin");
  const auto without = replayAgainstTruth(dir, "");
  std::printf("\nINT-005 noiseless: fitted table RMS %.5f\" (max %.5f\"), no table %.3f\"\n", with.rms_arcsec,
              with.max_arcsec, without.rms_arcsec);
  CHECK(with.valid > 10000);
  CHECK(with.rms_arcsec < 0.01);
  CHECK(without.rms_arcsec > 10.0);
  for (int m : {3, 5, 6, 7}) CHECK(with.rows_by_mode[m] > 0);

  const std::string noisy = tempDir();
  s.noise_cross_arcsec = 1.5;
  s.noise_roll_arcsec = 10.0;
  lfe::sim::writeSimpleScenario(s, noisy);
  o.forced_harmonics = lfe::sim::kLfeHarmonics;  // one orbit: no held-out orbit to choose M on
  const Fitted fn = fitScenario(noisy, o);
  writeTable(fn.fit.model, truth, s, noisy + "/fitted.bin");
  const auto fitted = replayAgainstTruth(noisy, noisy + "/fitted.bin");
  const auto ideal = replayAgainstTruth(noisy, noisy + "/table-true.bin");
  std::printf("INT-005 noisy: fitted table RMS %.4f\", true table %.4f\"\n", fitted.rms_arcsec, ideal.rms_arcsec);
  CHECK(fitted.rms_arcsec < 1.05 * ideal.rms_arcsec + 0.02);
  removeDir(dir);
  removeDir(noisy);
}

// INT-006: with another reference (AC) and an internal-only table, the board's output in every
// mode is the reference's datum: the AC pair frame of the true deformed heads (noiseless,
// M forced 8), to < 0.01" in each mode.
TEST(InternalFit, EveryModeOntoAnotherReference) {
  const std::string dir = tempDir();
  lfe::sim::SimpleScenario s = scenario(1.0, 0.0, 0.0, 8);
  s.outages = {{0, 600, 900}, {1, 1200, 1500}, {2, 1800, 2100}, {1, 2400, 2700}, {2, 2400, 2700},
               {0, 3000, 3300}, {2, 3000, 3300}, {0, 3600, 3900}, {1, 3600, 3900}};  // every mode
  lfe::sim::writeSimpleScenario(s, dir);
  lfe::sim::InternalFitOptions o;
  o.reference = lfe::Pair::AC;
  o.forced_harmonics = 8;
  Fitted f = fitScenario(dir, o);
  lfe::CoefficientTable t = f.fit.model;
  t.table_id = 9;
  t.valid_from_gps_s = static_cast<uint32_t>(s.t_start_s - 10.0);
  t.valid_until_gps_s = static_cast<uint32_t>(s.t_start_s + s.duration_s + 10.0);
  uint8_t img[lfe::kMaxTableImageSize];
  const size_t n = lfe::encodeTable(t, img, sizeof img);
  CHECK(n > 0);
  spit(dir + "/ac.bin", img, n);
  replayAgainstTruth(dir, dir + "/ac.bin");  // writes dir/replay.csv

  lfe::PairGeometry g;
  const int h1 = 0, h2 = 2;  // A, C
  lfe::makePairGeometry(lfe::math::boresightOf(lfe::math::toEigen(s.mission.compensator.q_body_from_sensor[h1])),
                        lfe::math::boresightOf(lfe::math::toEigen(s.mission.compensator.q_body_from_sensor[h2])), g);
  double sum2[8] = {}, worst = 0.0;
  int rows[8] = {};
  std::ifstream csv(dir + "/replay.csv");
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string c[6];
    for (auto& x : c) std::getline(ss, x, ',');
    const int mode = std::stoi(c[5]);
    if (mode == 0) continue;
    const double t_s = std::stod(c[0]);
    const lfe::sim::OrbitState orb = lfe::sim::orbitAt(s, t_s);
    lfe::PairAttitude pa;
    lfe::pairAttitude(lfe::math::boresightOf(lfe::sim::headInstallationTrue(s, h1, orb.u_rad)),
                      lfe::math::boresightOf(lfe::sim::headInstallationTrue(s, h2, orb.u_rad)), g, pa);
    const lfe::Quat ref = lfe::sim::bodyAttitude(orb) * pa.q_j2000_from_pair;  // q_j2000_from_AC
    const lfe::Quat out(std::stod(c[1]), std::stod(c[2]), std::stod(c[3]), std::stod(c[4]));
    const double e = out.angularDistance(ref) * kArcsecPerRad;
    sum2[mode] += e * e;
    ++rows[mode];
    worst = std::max(worst, e);
  }
  const char* names[8] = {"none", "A", "B", "AB", "C", "AC", "BC", "ABC"};
  std::printf("\nINT-006 reference AC:");
  for (int m = 1; m < 8; ++m) {
    CHECK(rows[m] > 100);
    const double rms = std::sqrt(sum2[m] / rows[m]);
    std::printf(" %s %.5f\"", names[m], rms);
    CHECK(rms < 0.01);
  }
  std::printf(" (worst %.5f\")\n", worst);
  removeDir(dir);
}
