// TableService (fsw/uplink): the lifecycle without packets. Requirement IDs: docs/design/uplink.md.
#include <cstdint>
#include <cstring>
#include <vector>

#include "compensator/compensator.hpp"
#include "support/uplink_fixture.hpp"
#include "table/table.hpp"
#include "uplink/table_service.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace uplink_test;

namespace {
constexpr double kT = 1400001000.0;  // inside the tables' window

int countEvents(TableService& s, TableEventId id, uint8_t* detail = nullptr) {
  TableEvent ev[TableService::kMaxEvents];
  int found = 0;
  const int n = s.takeEvents(ev, TableService::kMaxEvents);
  for (int i = 0; i < n; ++i) {
    if (ev[i].id == id) {
      ++found;
      if (detail) *detail = ev[i].detail;
    }
  }
  return found;
}
}  // namespace

TEST_GROUP(TableService) {
  Compensator comp;
  TableService svc;
  uint8_t detail = 0;
  // No configure(): the service needs none, and an unconfigured cycle still reports table flags.
  AckReason send(const TableCommand& c, double t = kT) { return svc.handle(c, t, comp, detail); }
  // One cycle as the runner runs it: the boundary (the switch), then one slice (here of the
  // pending activation's verification). Returns true when the table switched.
  bool cycle(double t) {
    const bool switched = svc.cycleBoundary(t, comp);
    AckReason r = AckReason::Accepted;
    uint8_t d = 0;
    (void)svc.runSlice(comp, r, d);
    return switched;
  }
  // Cycles from kT until the switch (0 if none within n).
  int cyclesUntilSwitch(int n = 200) {
    for (int k = 1; k <= n; ++k) {
      if (cycle(kT + 0.1 * k)) return k;
    }
    return 0;
  }
  void loadAll(uint16_t id, const std::vector<uint8_t>& img, size_t seg) {
    for (size_t off = 0; off < img.size(); off += seg) {
      const size_t n = img.size() - off < seg ? img.size() - off : seg;
      CHECK(send(loadCmd(id, img, off, n)) == AckReason::Accepted);
    }
  }
};

// UPL-003, UPL-005, UPL-006: load, validate, activate at the next cycle boundary.
TEST(TableService, FullLifecycle) {
  const std::vector<uint8_t> img = makeImage(7);
  loadAll(7, img, 500);
  CHECK(svc.bufferState() == BufferState::Complete);
  LONGS_EQUAL(1, countEvents(svc, TableEventId::Loaded));
  CHECK(send(simpleCmd(TcCode::Validate, 7)) == AckReason::Accepted);
  LONGS_EQUAL(1, countEvents(svc, TableEventId::ValidatedOk));
  CHECK(send(simpleCmd(TcCode::Activate, 7)) == AckReason::Accepted);
  CHECK_FALSE(comp.hasTable());  // only a request: nothing switched yet
  // The switch after one verification pass (24 slices of the 1,496-octet image, 27 of the
  // 1,688-octet standby), at the next boundary: cycle 52.
  LONGS_EQUAL(24 + 27 + 1, cyclesUntilSwitch());
  CHECK(comp.hasTable());
  LONGS_EQUAL(7, comp.table().table_id);
  LONGS_EQUAL(1, countEvents(svc, TableEventId::Activated));
  CHECK(svc.bufferState() == BufferState::Empty);
  LONGS_EQUAL(img.size(), svc.imageLength());
  CHECK(std::memcmp(svc.image(), img.data(), img.size()) == 0);
}

// UPL-003: reordered, duplicated and overlapping segments with the same octets are accepted.
TEST(TableService, SegmentsReorderedDuplicatedOverlapping) {
  const std::vector<uint8_t> img = makeImage(9);
  const size_t n = img.size();
  CHECK(send(loadCmd(9, img, n - 100, 100)) == AckReason::Accepted);  // last first
  CHECK(send(loadCmd(9, img, 0, 600)) == AckReason::Accepted);
  CHECK(send(loadCmd(9, img, 0, 600)) == AckReason::Accepted);        // duplicate
  CHECK(send(loadCmd(9, img, 500, 600)) == AckReason::Accepted);      // overlaps 500..599
  CHECK_FALSE(svc.bufferState() == BufferState::Complete);            // 1100..1395 missing
  CHECK(send(loadCmd(9, img, 1000, n - 1000 - 100)) == AckReason::Accepted);  // overlaps 1000..1099
  CHECK(svc.bufferState() == BufferState::Complete);
  CHECK(send(simpleCmd(TcCode::Validate, 9)) == AckReason::Accepted);
}

// UPL-003: a conflict, a bound violation or another table id is rejected and writes nothing.
TEST(TableService, SegmentRejections) {
  const std::vector<uint8_t> img = makeImage(9);
  CHECK(send(loadCmd(9, img, 0, 100)) == AckReason::Accepted);
  std::vector<uint8_t> other = img;
  other[50] ^= 0x01u;
  CHECK(send(loadCmd(9, other, 40, 100)) == AckReason::SegmentConflict);
  CHECK(send(loadCmd(10, img, 100, 100)) == AckReason::WrongTableId);
  TableCommand oob = loadCmd(9, img, img.size() - 10, 10);
  oob.length = 11;
  CHECK(send(oob) == AckReason::OutOfBounds);
  TableCommand big = loadCmd(9, img, 0, 10);
  big.image_length = static_cast<uint16_t>(kMaxTableImageSize + 1);
  CHECK(send(big) == AckReason::OutOfBounds);
  TableCommand other_len = loadCmd(9, img, 0, 10);
  other_len.image_length = static_cast<uint16_t>(img.size() - 4);
  CHECK(send(other_len) == AckReason::SegmentConflict);
  TableCommand empty = loadCmd(9, img, 0, 0);
  CHECK(send(empty) == AckReason::OutOfBounds);
  // The conflicting segment left no octet behind: 100 octets loaded, the original ones.
  LONGS_EQUAL(100, svc.status(comp).inactive_bytes_loaded);
  CHECK(std::memcmp(svc.image(), img.data(), 100) == 0);
}

// UPL-004: an interrupted upload is never validated or activated; the active table stays.
TEST(TableService, InterruptedUploadNeverActivated) {
  const std::vector<uint8_t> first = makeImage(3);
  loadAll(3, first, 999);
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Activate, 3)) == AckReason::Accepted);
  CHECK(cyclesUntilSwitch() > 0);
  const std::vector<uint8_t> img = makeImage(4);
  CHECK(send(loadCmd(4, img, 0, 500)) == AckReason::Accepted);
  CHECK(send(loadCmd(4, img, 1000, img.size() - 1000)) == AckReason::Accepted);  // 500..999 missing
  CHECK(send(simpleCmd(TcCode::Validate, 4)) == AckReason::Incomplete);
  CHECK(send(simpleCmd(TcCode::Activate, 4)) == AckReason::Incomplete);
  LONGS_EQUAL(0, cyclesUntilSwitch());
  LONGS_EQUAL(3, comp.table().table_id);
}

// UPL-007: unvalidated, failed, or modified after validation: never activated.
TEST(TableService, OnlyValidatedUnmodifiedBuffersActivate) {
  std::vector<uint8_t> img = makeImage(5);
  loadAll(5, img, 999);
  CHECK(send(simpleCmd(TcCode::Activate, 5)) == AckReason::NotValidated);
  CHECK(send(simpleCmd(TcCode::Validate, 5)) == AckReason::Accepted);
  svc.rawBufferForFaultInjection()[700] ^= 0x10u;  // an upset after validation
  CHECK(send(simpleCmd(TcCode::Activate, 5)) == AckReason::ModifiedAfterValidation);
  svc.rawBufferForFaultInjection()[700] ^= 0x10u;
  CHECK(send(simpleCmd(TcCode::Activate, 5)) == AckReason::Accepted);
  svc.rawBufferForFaultInjection()[701] ^= 0x01u;  // upset while the activation is pending
  LONGS_EQUAL(0, cyclesUntilSwitch());             // found by the verification pass
  CHECK_FALSE(comp.hasTable());
  LONGS_EQUAL(1, countEvents(svc, TableEventId::ActivationFailed));
  CHECK(svc.bufferState() == BufferState::Failed);
  CHECK(send(simpleCmd(TcCode::Activate, 5)) == AckReason::NotValidated);
}

// UPL-005: every single-bit corruption of an image, loaded segment by segment, fails validation
// with a table status, and such a buffer cannot be activated.
TEST(TableService, EverySingleBitCorruptionRejectedThroughUplink) {
  const std::vector<uint8_t> img = makeImage(6, 2, 0x0Bu);  // AB, AC, A: 64 + 3*3*5*4 + 4 = 248
  LONGS_EQUAL(248, img.size());
  for (size_t bit = 0; bit < img.size() * 8; ++bit) {
    std::vector<uint8_t> bad = img;
    bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    TableService s;
    CHECK(s.handle(loadCmd(6, bad, 0, 200), kT, comp, detail) == AckReason::Accepted);
    CHECK(s.handle(loadCmd(6, bad, 200, bad.size() - 200), kT, comp, detail) == AckReason::Accepted);
    const AckReason r = s.handle(simpleCmd(TcCode::Validate, 6), kT, comp, detail);
    CHECK_TEXT(r == AckReason::ValidationFailed, "a corrupted image validated");
    CHECK(detail != 0u && detail < static_cast<uint8_t>(TableStatus::kCount));
    CoefficientTable t;  // the check-only validator gives the decoder's status (TBL-015)
    LONGS_EQUAL(static_cast<int>(decodeTable(bad.data(), bad.size(), t)), detail);
    CHECK(s.handle(simpleCmd(TcCode::Activate, 6), kT, comp, detail) == AckReason::NotValidated);
    CHECK_FALSE(s.cycleBoundary(kT, comp));
  }
  CHECK_FALSE(comp.hasTable());
}

// UPL-005: the validator's reason is the acknowledgement's detail and the event's.
TEST(TableService, ValidationReasonReported) {
  std::vector<uint8_t> img = makeImage(8);
  img[img.size() - 1] ^= 0xFFu;  // the table CRC
  loadAll(8, img, 999);
  (void)countEvents(svc, TableEventId::Loaded);
  CHECK(send(simpleCmd(TcCode::Validate, 8)) == AckReason::ValidationFailed);
  LONGS_EQUAL(static_cast<int>(TableStatus::BadCrc), detail);
  uint8_t ev_detail = 0;
  LONGS_EQUAL(1, countEvents(svc, TableEventId::ValidationFailed, &ev_detail));
  LONGS_EQUAL(static_cast<int>(TableStatus::BadCrc), ev_detail);
  LONGS_EQUAL(static_cast<int>(TableStatus::BadCrc), svc.status(comp).last_table_status);
}

// UPL-006: activation at a commanded GPS time happens at the first cycle epoch >= that time.
TEST(TableService, ActivationAtCommandedTime) {
  const std::vector<uint8_t> img = makeImage(11);
  loadAll(11, img, 999);
  CHECK(send(simpleCmd(TcCode::Validate, 11)) == AckReason::Accepted);
  TableCommand act = simpleCmd(TcCode::Activate, 11);
  act.activation = ActivationMode::AtTime;
  act.activate_at_gps_s = kT - 1.0;
  CHECK(send(act) == AckReason::TimeInPast);
  act.activate_at_gps_s = kT + 10.0;
  CHECK(send(act) == AckReason::Accepted);
  CHECK(send(loadCmd(11, img, 0, 10)) == AckReason::Busy);  // buffer frozen while pending
  CHECK(svc.status(comp).activation_pending);
  // The verification pass (51 cycles) ends long before: the switch is at the commanded epoch.
  for (int k = 0; k < 100; ++k) CHECK_FALSE(cycle(kT + 0.1 * k));  // .. kT + 9.9
  CHECK_FALSE(comp.hasTable());
  CHECK(cycle(kT + 10.0));
  LONGS_EQUAL(11, comp.table().table_id);
}

// UPL-008: abort discards the inactive buffer (and a pending activation), not the active table.
TEST(TableService, AbortDiscards) {
  CHECK(send(simpleCmd(TcCode::Abort, 0)) == AckReason::BufferEmpty);
  const std::vector<uint8_t> img = makeImage(12);
  loadAll(12, img, 999);
  CHECK(send(simpleCmd(TcCode::Validate, 12)) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Activate, 12)) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Abort, 13)) == AckReason::WrongTableId);
  CHECK(send(simpleCmd(TcCode::Abort, 12)) == AckReason::Accepted);
  CHECK(svc.bufferState() == BufferState::Empty);
  CHECK_FALSE(svc.cycleBoundary(kT, comp));
  CHECK_FALSE(comp.hasTable());
  CHECK(send(simpleCmd(TcCode::Validate, 12)) == AckReason::BufferEmpty);
  loadAll(12, img, 999);  // a new upload starts from an empty buffer
  CHECK(send(simpleCmd(TcCode::Validate, 12)) == AckReason::Accepted);
}

// UPL-009: at valid_until the Compensator stops applying the table (flag), the service reports
// `expired` once and the status says so.
TEST(TableService, ExpiryPolicy) {
  const std::vector<uint8_t> img = makeImage(14);
  CHECK(comp.installTable(img.data(), img.size()) == TableStatus::Ok);
  const double until = static_cast<double>(comp.table().valid_until_gps_s);
  svc.cycleBoundary(until - 0.1, comp);
  LONGS_EQUAL(0, countEvents(svc, TableEventId::Expired));
  CHECK_FALSE(svc.status(comp).active_expired);
  svc.cycleBoundary(until, comp);
  svc.cycleBoundary(until + 0.1, comp);
  LONGS_EQUAL(1, countEvents(svc, TableEventId::Expired));
  CHECK(svc.status(comp).active_expired);
  CycleOutput out{};
  comp.step(until + 0.2, out);
  CHECK((out.flags & out_flags::kTableOutOfWindow) != 0u);
  LONGS_EQUAL(0, out.table_id);
}

// Names are stable (summaries, reports).
TEST(TableService, Names) {
  STRCMP_EQUAL("accepted", ackReasonName(AckReason::Accepted));
  STRCMP_EQUAL("time_in_past", ackReasonName(AckReason::TimeInPast));
  STRCMP_EQUAL("unknown", ackReasonName(AckReason::kCount));
  STRCMP_EQUAL("store_corrupt", tableEventName(TableEventId::StoreCorrupt));
  STRCMP_EQUAL("activation_failed", tableEventName(TableEventId::ActivationFailed));
}
