// TableService (fsw/uplink): the refusal reason of every TC in every buffer state, in the order
// the acknowledgement table of docs/icd/telecommands.md gives them, and the event queue's bound.
// Requirement IDs: docs/design/uplink.md.
#include <cmath>
#include <cstdint>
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

TableCommand activateAt(uint16_t id, double t) {
  TableCommand a = simpleCmd(TcCode::Activate, id);
  a.activation = ActivationMode::AtTime;
  a.activate_at_gps_s = t;
  return a;
}

TableCommand dumpCmd(DumpWhich which, uint16_t segment = 256) {
  TableCommand d = simpleCmd(TcCode::Dump, 0);
  d.dump_which = which;
  d.dump_segment_bytes = segment;
  return d;
}
}  // namespace

TEST_GROUP(TableServiceRefusals) {
  Compensator comp;
  TableService svc;
  uint8_t detail = 0;
  AckReason send(const TableCommand& c, double t = kT) { return svc.handle(c, t, comp, detail); }
  void loadAll(uint16_t id, const std::vector<uint8_t>& img) {
    for (size_t off = 0; off < img.size(); off += 999) {
      const size_t n = img.size() - off < 999 ? img.size() - off : 999;
      CHECK(send(loadCmd(id, img, off, n)) == AckReason::Accepted);
    }
  }
  void takeAll() {
    TableEvent ev[TableService::kMaxEvents];
    (void)svc.takeEvents(ev, TableService::kMaxEvents);
  }
};

// Empty buffer: VALIDATE, ACTIVATE, ABORT and DUMP inactive have nothing to work on
// (buffer_empty); STATUS is accepted; an unknown code is unknown_command. Counters count all.
TEST(TableServiceRefusals, EmptyBuffer) {
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::BufferEmpty);
  CHECK(send(simpleCmd(TcCode::Activate, 3)) == AckReason::BufferEmpty);
  CHECK(send(simpleCmd(TcCode::Abort, 0)) == AckReason::BufferEmpty);
  CHECK(send(dumpCmd(DumpWhich::Inactive)) == AckReason::BufferEmpty);
  CHECK(send(dumpCmd(DumpWhich::Active)) == AckReason::BufferEmpty);  // no active table either
  CHECK(send(simpleCmd(TcCode::Status, 0)) == AckReason::Accepted);
  TableCommand unknown = simpleCmd(TcCode::Status, 0);
  unknown.code = static_cast<TcCode>(7);
  CHECK(send(unknown) == AckReason::UnknownCommand);
  LONGS_EQUAL(0, detail);
  const TableServiceStatus s = svc.status(comp);
  LONGS_EQUAL(1, s.tc_accepted);
  LONGS_EQUAL(6, s.tc_rejected);
  CHECK(s.buffer_state == BufferState::Empty);
  LONGS_EQUAL(0, s.inactive_table_id);
  LONGS_EQUAL(0, s.inactive_image_length);
}

// LOAD bounds (out_of_bounds): image_length below the smallest image (header + CRC, 68) or above
// the largest valid one (1,496), a segment without octets or data, a segment ending beyond image_length. Nothing written.
TEST(TableServiceRefusals, LoadBounds) {
  const std::vector<uint8_t> img = makeImage(3);
  TableCommand small = loadCmd(3, img, 0, 16);
  small.image_length = static_cast<uint16_t>(kTableHeaderSize + kTableCrcSize - 1u);
  CHECK(send(small) == AckReason::OutOfBounds);
  small.image_length = static_cast<uint16_t>(kTableHeaderSize + kTableCrcSize);  // the smallest: in bounds
  CHECK(send(small) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Abort, 3)) == AckReason::Accepted);
  TableCommand large = loadCmd(3, img, 0, 16);
  large.image_length = static_cast<uint16_t>(kMaxValidTableImageSize + 1u);  // 1,497: cannot validate
  CHECK(send(large) == AckReason::OutOfBounds);
  large.image_length = static_cast<uint16_t>(kMaxValidTableImageSize);
  CHECK(send(large) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Abort, 3)) == AckReason::Accepted);
  TableCommand noData = loadCmd(3, img, 0, 16);
  noData.data = nullptr;
  CHECK(send(noData) == AckReason::OutOfBounds);
  TableCommand beyond = loadCmd(3, img, img.size() - 8, 8);
  beyond.offset = static_cast<uint16_t>(img.size() - 7);
  CHECK(send(beyond) == AckReason::OutOfBounds);
  LONGS_EQUAL(0, svc.status(comp).inactive_bytes_loaded);
  CHECK(svc.bufferState() == BufferState::Empty);
}

// Loading (octets missing): VALIDATE/ACTIVATE/DUMP inactive are incomplete, but a wrong id is
// wrong_table_id first; ABORT 0 discards whatever is loading.
TEST(TableServiceRefusals, LoadingBuffer) {
  const std::vector<uint8_t> img = makeImage(3);
  CHECK(send(loadCmd(3, img, 0, 100)) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Validate, 4)) == AckReason::WrongTableId);
  CHECK(send(simpleCmd(TcCode::Activate, 4)) == AckReason::WrongTableId);
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::Incomplete);
  CHECK(send(simpleCmd(TcCode::Activate, 3)) == AckReason::Incomplete);
  CHECK(send(dumpCmd(DumpWhich::Inactive)) == AckReason::Incomplete);
  const TableServiceStatus s = svc.status(comp);
  CHECK(s.buffer_state == BufferState::Loading);
  LONGS_EQUAL(3, s.inactive_table_id);
  LONGS_EQUAL(img.size(), s.inactive_image_length);
  LONGS_EQUAL(100, s.inactive_bytes_loaded);
  CHECK(send(simpleCmd(TcCode::Abort, 0)) == AckReason::Accepted);  // 0: whatever it holds
  CHECK(svc.bufferState() == BufferState::Empty);
}

// DUMP arguments (bad_argument): a segment under 64 octets, a selector not 0/1; checked before
// the buffer. DUMP inactive of a complete buffer is accepted; DUMP active needs the idle buffer.
TEST(TableServiceRefusals, DumpArgumentsAndBusy) {
  CHECK(send(dumpCmd(DumpWhich::Inactive, TableService::kMinDumpSegmentBytes - 1u)) == AckReason::BadArgument);
  CHECK(send(dumpCmd(static_cast<DumpWhich>(2))) == AckReason::BadArgument);
  CHECK(send(dumpCmd(DumpWhich::Inactive, TableService::kMinDumpSegmentBytes)) == AckReason::BufferEmpty);
  const std::vector<uint8_t> active = makeImage(2);
  CHECK(comp.installTable(active.data(), active.size()) == TableStatus::Ok);
  CHECK(send(dumpCmd(DumpWhich::Active)) == AckReason::Accepted);
  const std::vector<uint8_t> img = makeImage(3);
  CHECK(send(loadCmd(3, img, 0, 100)) == AckReason::Accepted);
  CHECK(send(dumpCmd(DumpWhich::Active)) == AckReason::Busy);  // the inactive buffer is in use
  loadAll(3, img);
  CHECK(send(dumpCmd(DumpWhich::Inactive)) == AckReason::Accepted);
}

// Complete: ACTIVATE is not_validated with the last validation status as detail (0: never
// validated). A validation failure (the image's CRC) keeps the buffer Failed: ACTIVATE answers
// not_validated with that status; a LOAD repeating the same octets is still accepted.
TEST(TableServiceRefusals, CompleteAndFailedBuffer) {
  std::vector<uint8_t> img = makeImage(3);
  loadAll(3, img);
  CHECK(send(simpleCmd(TcCode::Activate, 3)) == AckReason::NotValidated);
  LONGS_EQUAL(0, detail);
  img[img.size() - 1] ^= 0x01u;  // load a bad image instead
  CHECK(send(simpleCmd(TcCode::Abort, 3)) == AckReason::Accepted);
  loadAll(3, img);
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::ValidationFailed);
  CHECK(svc.bufferState() == BufferState::Failed);
  CHECK(send(simpleCmd(TcCode::Activate, 3)) == AckReason::NotValidated);
  LONGS_EQUAL(static_cast<int>(TableStatus::BadCrc), detail);
  CHECK(send(loadCmd(3, img, 0, 100)) == AckReason::Accepted);  // retransmission: same octets
  CHECK(svc.bufferState() == BufferState::Failed);
}

// VALIDATE of an image whose own table_id is not the commanded one: wrong_table_id, the buffer
// Failed, a validation_failed event with detail 0 and the image's id as aux.
TEST(TableServiceRefusals, ImageIdNotTheCommandedOne) {
  const std::vector<uint8_t> img = makeImage(8);  // the image says table 8
  loadAll(5, img);                                // loaded as table 5
  takeAll();
  CHECK(send(simpleCmd(TcCode::Validate, 5)) == AckReason::WrongTableId);
  CHECK(svc.bufferState() == BufferState::Failed);
  TableEvent ev[TableService::kMaxEvents];
  LONGS_EQUAL(1, svc.takeEvents(ev, TableService::kMaxEvents));
  CHECK(ev[0].id == TableEventId::ValidationFailed);
  LONGS_EQUAL(0, ev[0].detail);
  LONGS_EQUAL(5, ev[0].table_id);
  LONGS_EQUAL(8, ev[0].aux);
  CHECK(send(simpleCmd(TcCode::Activate, 5)) == AckReason::NotValidated);
}

// Validated: ACTIVATE with a mode not 0/1 is bad_argument, a NaN time time_in_past, a wrong id
// wrong_table_id; once pending, LOAD/VALIDATE/ACTIVATE are busy (the buffer is frozen), DUMP
// inactive still reads it; the status shows the pending time; ABORT cancels the activation.
TEST(TableServiceRefusals, ValidatedAndPending) {
  const std::vector<uint8_t> img = makeImage(3);
  loadAll(3, img);
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::Accepted);
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::Accepted);  // again: still valid
  CHECK(send(simpleCmd(TcCode::Activate, 4)) == AckReason::WrongTableId);
  TableCommand mode2 = simpleCmd(TcCode::Activate, 3);
  mode2.activation = static_cast<ActivationMode>(2);
  CHECK(send(mode2) == AckReason::BadArgument);
  CHECK(send(activateAt(3, std::nan(""))) == AckReason::TimeInPast);
  CHECK(send(activateAt(3, kT)) == AckReason::Accepted);  // the current epoch is not the past
  CHECK(send(loadCmd(3, img, 0, 10)) == AckReason::Busy);
  CHECK(send(simpleCmd(TcCode::Validate, 3)) == AckReason::Busy);
  CHECK(send(activateAt(3, kT + 5.0)) == AckReason::Busy);
  CHECK(send(simpleCmd(TcCode::Validate, 4)) == AckReason::WrongTableId);  // id checked first
  CHECK(send(dumpCmd(DumpWhich::Inactive)) == AckReason::Accepted);
  const TableServiceStatus s = svc.status(comp);
  CHECK(s.activation_pending);
  CHECK(s.pending_mode == ActivationMode::AtTime);
  DOUBLES_EQUAL(kT, s.pending_at_gps_s, 0.0);
  CHECK(send(simpleCmd(TcCode::Abort, 3)) == AckReason::Accepted);
  CHECK_FALSE(svc.status(comp).activation_pending);
  DOUBLES_EQUAL(0.0, svc.status(comp).pending_at_gps_s, 0.0);
  CHECK_FALSE(svc.cycleBoundary(kT + 1.0, comp));
  CHECK_FALSE(comp.hasTable());
}

// At most kMaxEvents are queued; the rest are counted lost. takeEvents with a smaller capacity
// keeps the remainder, oldest first.
TEST(TableServiceRefusals, EventQueueBound) {
  for (uint16_t i = 0; i < TableService::kMaxEvents + 3; ++i) svc.postEvent(TableEventId::Aborted, 0, i, 0);
  LONGS_EQUAL(3, svc.eventsLost());
  TableEvent ev[TableService::kMaxEvents];
  LONGS_EQUAL(3, svc.takeEvents(ev, 3));
  LONGS_EQUAL(0, ev[0].table_id);
  LONGS_EQUAL(2, ev[2].table_id);
  LONGS_EQUAL(TableService::kMaxEvents - 3, svc.takeEvents(ev, TableService::kMaxEvents));
  LONGS_EQUAL(3, ev[0].table_id);
  LONGS_EQUAL(0, svc.takeEvents(ev, TableService::kMaxEvents));
}

// UPL-009: expiry is reported once per active table: a new table activated after an expired one
// and expired in its turn is reported again.
TEST(TableServiceRefusals, ExpiryReportedPerTable) {
  std::vector<uint8_t> img = makeImage(14);
  CHECK(comp.installTable(img.data(), img.size()) == TableStatus::Ok);
  const double until = static_cast<double>(comp.table().valid_until_gps_s);
  svc.cycleBoundary(until, comp);
  takeAll();
  CHECK(svc.status(comp).active_expired);
  img = makeImage(15);  // the same window
  CHECK(comp.installTable(img.data(), img.size()) == TableStatus::Ok);
  CHECK_FALSE(svc.status(comp).active_expired);  // the flag is the reported table's
  svc.cycleBoundary(until + 1.0, comp);
  TableEvent ev[TableService::kMaxEvents];
  LONGS_EQUAL(1, svc.takeEvents(ev, TableService::kMaxEvents));
  CHECK(ev[0].id == TableEventId::Expired);
  LONGS_EQUAL(15, ev[0].table_id);
  STRCMP_EQUAL("unknown", tableEventName(static_cast<TableEventId>(11)));
  STRCMP_EQUAL("unknown", tableEventName(TableEventId{}));
}
