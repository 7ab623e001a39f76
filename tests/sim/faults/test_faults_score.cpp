// The fault campaign's scorer and verdict (docs/design/faults.md, FLT-002..FLT-005): the rules that
// decide a case, on hand-made outputs, so that each rule is shown to fail when it should.
#include <cmath>
#include <string>
#include <vector>

#include "faults/campaign.hpp"
#include "math/rotation.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

namespace f = lfe::sim::faults;
constexpr double kT0 = 1400000000.0;
constexpr uint16_t kGood = lfe::out_flags::kAttitudeValid | lfe::out_flags::kInternalCorrected |
                           lfe::out_flags::kExternalCorrected;
constexpr double kRadPerArcsec = M_PI / 648000.0;

// 100 s of 10 Hz outputs, camera attitude a slow rotation about z.
std::vector<lfe::CycleOutput> nominal() {
  std::vector<lfe::CycleOutput> v;
  for (int k = 0; k < 1000; ++k) {
    lfe::CycleOutput o{};
    o.t_s = kT0 + 0.1 * k;
    const double a = 1e-4 * k;
    o.q_j2000_from_cam = lfe::WireQuat{std::cos(a / 2), 0.0, 0.0, std::sin(a / 2)};
    o.mode = lfe::Mode::ABC;
    o.flags = kGood;
    o.table_id = 1;
    v.push_back(o);
  }
  return v;
}

// Turns the output by `arcsec` about x and sets extra flags.
void offset(lfe::CycleOutput& o, double arcsec, uint16_t flags) {
  const lfe::Quat r(Eigen::AngleAxisd(arcsec * kRadPerArcsec, lfe::Vec3::UnitX()));
  o.q_j2000_from_cam = lfe::math::toWire(lfe::math::toEigen(o.q_j2000_from_cam) * r);
  o.flags = static_cast<uint16_t>(o.flags | flags);
}

f::ScoreOptions window(uint16_t excusing) {
  f::ScoreOptions s;
  s.excusing_flags = excusing;
  s.fault_start_s = kT0 + 30.0;
  s.fault_end_s = kT0 + 40.0;
  return s;
}

// Cycles of [from, to) s after kT0 offset by arcsec with flags.
std::vector<lfe::CycleOutput> faulted(double from, double to, double arcsec, uint16_t flags) {
  std::vector<lfe::CycleOutput> v = nominal();
  for (auto& o : v) {
    if (o.t_s >= kT0 + from - 1e-6 && o.t_s < kT0 + to - 1e-6) offset(o, arcsec, flags);
  }
  return v;
}

f::CaseResult caseWith(const f::Score& s) {
  f::CaseResult r;
  r.name = "unit";
  r.score = s;
  r.max_recovery_s = 1.0;
  r.packets.injected = r.packets.received = r.packets.accepted = 10;
  return r;
}

}  // namespace

TEST_GROUP(FaultScore){};

// FLT-003: the nominal against itself: no error, recovered at the fault's end.
TEST(FaultScore, IdenticalRunIsClean) {
  const f::Score s = f::scoreOutputs(nominal(), nominal(), window(0));
  CHECK_EQUAL(1000u, s.cycles);
  CHECK_EQUAL(0u, s.missing_cycles);
  CHECK_EQUAL(0u, s.over_threshold_cycles);
  DOUBLES_EQUAL(0.0, s.max_error_arcsec, 1e-9);
  CHECK(s.recovered);
  DOUBLES_EQUAL(0.0, s.recovery_s, 1e-12);
}

// FLT-003: 2" off without a flag fails; with a flag of the case's set it passes; with a flag the
// case does not count (a deliberately wrong expectation: no_table for a head fault) it fails.
TEST(FaultScore, UnflaggedErrorFailsFlaggedPasses) {
  const uint16_t degraded = lfe::out_flags::kDegraded;
  f::Score s = f::scoreOutputs(nominal(), faulted(30, 40, 2.0, 0), window(degraded));
  CHECK_EQUAL(100u, s.over_threshold_unflagged_cycles);
  DOUBLES_EQUAL(2.0, s.max_unflagged_error_arcsec, 1e-6);
  f::CaseResult r = caseWith(s);
  f::judge(r, 0);
  CHECK_FALSE(r.passed);
  CHECK(r.failures.at(0).find("100 outputs more than 1\"") != std::string::npos);

  s = f::scoreOutputs(nominal(), faulted(30, 40, 2.0, degraded), window(degraded));
  CHECK_EQUAL(100u, s.over_threshold_cycles);
  CHECK_EQUAL(0u, s.over_threshold_unflagged_cycles);
  CHECK_EQUAL(100u, s.flagged_cycles);
  r = caseWith(s);
  f::judge(r, 0);
  CHECK(r.passed);

  s = f::scoreOutputs(nominal(), faulted(30, 40, 2.0, degraded), window(lfe::out_flags::kNoTable));
  CHECK_EQUAL(100u, s.over_threshold_unflagged_cycles);
  r = caseWith(s);
  f::judge(r, 0);
  CHECK_FALSE(r.passed);
}

// FLT-003: 0.9" is inside the threshold, flag or not; an output without attitude_valid is "no
// output" and never an error.
TEST(FaultScore, ThresholdAndNoOutput) {
  f::Score s = f::scoreOutputs(nominal(), faulted(30, 40, 0.9, 0), window(0));
  CHECK_EQUAL(0u, s.over_threshold_cycles);
  DOUBLES_EQUAL(0.9, s.max_unflagged_error_arcsec, 1e-6);
  std::vector<lfe::CycleOutput> v = faulted(30, 40, 50.0, 0);
  for (auto& o : v) {
    if (o.t_s >= kT0 + 30.0 - 1e-6 && o.t_s < kT0 + 40.0 - 1e-6) o.flags = 0;  // attitude not valid
  }
  s = f::scoreOutputs(nominal(), v, window(0));
  CHECK_EQUAL(100u, s.no_output_cycles);
  CHECK_EQUAL(0u, s.over_threshold_unflagged_cycles);
  CHECK(s.recovered);
  DOUBLES_EQUAL(0.0, s.recovery_s, 1e-9);
}

// FLT-004: recovery counts from the fault's end to the first epoch after which every output is
// good; a warning flag the nominal lacks, a missing epoch, or an error above 1" are not good.
TEST(FaultScore, RecoveryTime) {
  const uint16_t prop = lfe::out_flags::kPhasePropagated;
  f::Score s = f::scoreOutputs(nominal(), faulted(30, 41.5, 0.1, prop), window(prop));
  CHECK(s.recovered);
  DOUBLES_EQUAL(1.5, s.recovery_s, 1e-9);
  CHECK_EQUAL(15u, s.recovery_cycles);
  f::CaseResult r = caseWith(s);
  f::judge(r, 0);  // bound 1.0 s
  CHECK_FALSE(r.passed);
  CHECK(r.failures.at(0).find("recovery 1.5 s") != std::string::npos);

  std::vector<lfe::CycleOutput> v = nominal();
  v.erase(v.begin() + 450);  // t = 45.0 s missing
  s = f::scoreOutputs(nominal(), v, window(0));
  CHECK_EQUAL(1u, s.missing_cycles);
  DOUBLES_EQUAL(5.1, s.recovery_s, 1e-9);

  s = f::scoreOutputs(nominal(), faulted(30, 100, 3.0, prop), window(prop));  // bad to the end
  CHECK_FALSE(s.recovered);
  r = caseWith(s);
  f::judge(r, 0);
  CHECK_FALSE(r.passed);
}

// FLT-002: accepted + rejected = received; every injected packet received or lost in framing, and
// a loss only as whole packets of the size the case allows.
TEST(FaultScore, Accounting) {
  f::Accounting a;
  a.injected = 100;
  a.received = 98;
  a.accepted = 90;
  a.rejected_total = 8;
  a.lost_in_framing = 2;
  a.bytes_read = 5100;
  a.bytes_framed = 4998;
  a.bytes_skipped = 102;
  CHECK_EQUAL(std::string(""), f::checkAccounting(a, 51));
  CHECK(f::checkAccounting(a, 0).find("lost in framing") != std::string::npos);  // no loss allowed
  CHECK(f::checkAccounting(a, 67).find("lost in framing") != std::string::npos);  // not whole packets
  a.rejected_total = 7;
  CHECK(f::checkAccounting(a, 51).find("board: accepted 90 + rejected 7 != received 98") != std::string::npos);
  a.rejected_total = 8;
  a.lost_in_framing = 1;
  CHECK(f::checkAccounting(a, 51).find("link") != std::string::npos);
  a.lost_in_framing = 2;
  a.bytes_framed = 4997;
  CHECK(f::checkAccounting(a, 51).find("stream") != std::string::npos);
}

// FLT-005: a failed expectation, a crash and a TC that was not acknowledged each fail the case;
// the JSON form of a result reads back into the same result.
TEST(FaultScore, VerdictAndJson) {
  f::CaseResult r = caseWith(f::scoreOutputs(nominal(), nominal(), window(0)));
  r.expectations.push_back(f::Expectation{"rejected.stale", 300.0, 299.0, false});
  f::judge(r, 0);
  CHECK_FALSE(r.passed);
  CHECK(r.failures.at(0).find("expected rejected.stale = 300, got 299") != std::string::npos);

  f::CaseResult c = caseWith(f::Score{});
  c.signal = 11;
  f::judge(c, 0);
  CHECK_FALSE(c.passed);
  CHECK_EQUAL(std::string("crashed (signal 11)"), c.failures.at(0));

  f::CaseResult t = caseWith(f::scoreOutputs(nominal(), nominal(), window(0)));
  t.tc_injected = 5;
  t.tc_received = 5;
  t.tc_acks = 4;
  f::judge(t, 0);
  CHECK_FALSE(t.passed);

  const f::CaseResult back = f::caseFromJson(f::toJson(r));
  CHECK_EQUAL(r.name, back.name);
  CHECK_EQUAL(r.passed, back.passed);
  CHECK(r.failures == back.failures);
  CHECK_EQUAL(r.score.cycles, back.score.cycles);
  CHECK_EQUAL(r.expectations.size(), back.expectations.size());
  DOUBLES_EQUAL(r.expectations[0].actual, back.expectations[0].actual, 0.0);
}
