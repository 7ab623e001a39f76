// TableService (fsw/uplink): bounded work per cycle (UPL-019). Every TC's work proceeds in
// runSlice(), one slice per cycle; the counts below are the ICD's latencies (docs/icd/telecommands.md
// "Latency"), derived independently from the slice sizes: 64 octets of CRC / comparison / copy, one
// axis of 17 coefficients, one dump segment of at most 128 octets.
#include <cstdint>
#include <cstring>
#include <vector>

#include "compensator/compensator.hpp"
#include "support/uplink_fixture.hpp"
#include "table/crc32.hpp"
#include "table/table.hpp"
#include "uplink/table_service.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace uplink_test;

namespace {
constexpr double kT = 1400001000.0;
constexpr int ceilDiv(int a, int b) { return (a + b - 1) / b; }
constexpr int kImage = 1496;                                    // the largest valid image
constexpr int kStandby = static_cast<int>(sizeof(CoefficientTable));  // 1,688 octets
constexpr int kCheckSlices = 1 + ceilDiv(kImage - 4, 64) + 1 + 7 * 3 + 1;  // header, CRC, fields, axes, absent set
constexpr int kSealSlices = ceilDiv(kStandby, 64);
constexpr int kVerifySlices = ceilDiv(kImage, 64) + ceilDiv(kStandby, 64);
}  // namespace

TEST_GROUP(TableServiceSlices) {
  Compensator comp;
  TableService svc;
  AckReason reason = AckReason::Accepted;
  uint8_t detail = 0;
  int segments = 0;
  std::vector<DumpSegment> dumped;
  // Begins cmd, then one slice per cycle until it completes. Returns the number of slices (0: the
  // TC completed in begin()); reason/detail: its acknowledgement.
  int runTc(const TableCommand& c, double t = kT) {
    dumped.clear();
    if (svc.begin(c, t, comp, reason, detail)) return 0;
    for (int k = 1; k <= TableService::kMaxSlicesPerTc; ++k) {
      CHECK(svc.tcInProgress());
      const bool done = svc.runSlice(comp, reason, detail);
      DumpSegment seg{};
      if (svc.takeDumpSegment(seg)) dumped.push_back(seg);
      if (done) {
        CHECK_FALSE(svc.tcInProgress());
        return k;
      }
    }
    FAIL("the TC never completed");
    return -1;
  }
  void loadLargest(uint16_t id, const std::vector<uint8_t>& img) {
    LONGS_EQUAL(kImage, img.size());
    LONGS_EQUAL(ceilDiv(999, 64), runTc(loadCmd(id, img, 0, 999)));           // copy only
    CHECK(reason == AckReason::Accepted);
    LONGS_EQUAL(2 * ceilDiv(kImage - 999, 64), runTc(loadCmd(id, img, 999, kImage - 999)));  // compare, copy
    CHECK(reason == AckReason::Accepted);
    CHECK(svc.bufferState() == BufferState::Complete);
  }
  bool cycle(double t) {
    const bool sw = svc.cycleBoundary(t, comp);
    AckReason r = AckReason::Accepted;
    uint8_t d = 0;
    CHECK_FALSE(svc.runSlice(comp, r, d));  // no TC in progress: the verification only
    return sw;
  }
};

// UPL-019: LOAD, VALIDATE, ACTIVATE, the switch and DUMP of the largest image take exactly the
// documented number of cycles; refusals, ABORT and STATUS complete at once.
TEST(TableServiceSlices, LatenciesOfTheLargestImage) {
  const std::vector<uint8_t> img = makeImage(5);
  loadLargest(5, img);
  LONGS_EQUAL(ceilDiv(999, 64), runTc(loadCmd(5, img, 0, 999)));  // a retransmission: compared only
  CHECK(reason == AckReason::Accepted);
  LONGS_EQUAL(kCheckSlices + kSealSlices, runTc(simpleCmd(TcCode::Validate, 5)));  // 48 + 27 = 75
  CHECK(reason == AckReason::Accepted);
  CHECK(svc.bufferState() == BufferState::Validated);
  LONGS_EQUAL(kVerifySlices, runTc(simpleCmd(TcCode::Activate, 5)));  // 24 + 27 = 51
  CHECK(reason == AckReason::Accepted);
  CHECK(svc.status(comp).activation_pending);
  LONGS_EQUAL(0, runTc(simpleCmd(TcCode::Status, 0)));
  CHECK(reason == AckReason::Accepted);
  LONGS_EQUAL(0, runTc(simpleCmd(TcCode::Validate, 5)));
  CHECK(reason == AckReason::Busy);
  int k = 1;
  while (!cycle(kT + 0.1 * k) && k < 500) ++k;
  LONGS_EQUAL(kVerifySlices + 1, k);  // one more pass, then the switch at the next boundary
  LONGS_EQUAL(5, comp.table().table_id);
  // DUMP of the active table: 1 header + 21 axes + 24 CRC slices re-encode it, then 12 segments.
  TableCommand d = simpleCmd(TcCode::Dump, 0);
  d.dump_which = DumpWhich::Active;
  d.dump_segment_bytes = 999;  // capped at 128 octets per segment (one per cycle)
  LONGS_EQUAL(1 + 21 + ceilDiv(kImage - 4, 64) + ceilDiv(kImage, 128), runTc(d));
  CHECK(reason == AckReason::Accepted);
  LONGS_EQUAL(ceilDiv(kImage, 128), dumped.size());
  std::vector<uint8_t> back(kImage, 0);
  for (const DumpSegment& s : dumped) {
    CHECK(s.length <= TableService::kMaxDumpSegmentBytes);
    LONGS_EQUAL(5, s.table_id);
    LONGS_EQUAL(kImage, s.image_length);
    std::memcpy(back.data() + s.offset, s.data, s.length);
  }
  CHECK(back == img);  // TBL-001: the re-encoded table is the uplinked image
  LONGS_EQUAL(0, runTc(simpleCmd(TcCode::Abort, 0)));
  CHECK(reason == AckReason::BufferEmpty);
}

// UPL-019: a LOAD whose last compared octet differs is refused after the comparison slices and has
// written nothing (the comparison precedes any copy).
TEST(TableServiceSlices, LateConflictWritesNothing) {
  const std::vector<uint8_t> img = makeImage(6);
  CHECK(svc.handle(loadCmd(6, img, 0, 999), kT, comp, detail) == AckReason::Accepted);
  std::vector<uint8_t> other = img;
  other[998] ^= 0x01u;  // the last octet of the overlap
  TableCommand c = loadCmd(6, other, 500, 996);  // overlaps 500..998, then 497 new octets
  LONGS_EQUAL(ceilDiv(499, 64), runTc(c));
  CHECK(reason == AckReason::SegmentConflict);
  LONGS_EQUAL(999, svc.status(comp).inactive_bytes_loaded);
  CHECK(std::memcmp(svc.image(), img.data(), 999) == 0);
}

// UPL-005, UPL-019: the sliced VALIDATE (one checker step per cycle, decoding into the standby)
// reports exactly validateTable's status for every single-bit corruption of the largest image
// (11,968 flips through the service's own buffer) and for corrupt fields under a good CRC.
TEST(TableServiceSlices, SlicedValidationEqualsValidateTable) {
  const std::vector<uint8_t> img = makeImage(8);
  loadLargest(8, img);
  uint8_t* raw = svc.rawBufferForFaultInjection();
  long flips = 0;
  for (size_t bit = 0; bit < img.size() * 8; ++bit) {
    raw[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    const TableStatus expected = validateTable(raw, img.size(), nullptr);
    CHECK(runTc(simpleCmd(TcCode::Validate, 8)) > 0);
    CHECK(reason == AckReason::ValidationFailed);
    LONGS_EQUAL(static_cast<int>(expected), detail);
    raw[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    ++flips;
  }
  LONGS_EQUAL(11968L, flips);
  // Corrupt fields, the CRC resealed: every header octet (but table_id's) set to 0x00, 0x7F, 0xFF.
  for (size_t off = 0; off < kTableHeaderSize; ++off) {
    if (off == 6 || off == 7) continue;
    for (const uint8_t v : {uint8_t{0x00}, uint8_t{0x7F}, uint8_t{0xFF}}) {
      const uint8_t keep = raw[off];
      raw[off] = v;
      const uint32_t crc_keep = (static_cast<uint32_t>(raw[1492]) << 24) | (static_cast<uint32_t>(raw[1493]) << 16) |
                                (static_cast<uint32_t>(raw[1494]) << 8) | raw[1495];
      const uint32_t crc = crc32(raw, 1492);
      for (int i = 0; i < 4; ++i) raw[1492 + i] = static_cast<uint8_t>(crc >> (24 - 8 * i));
      const TableStatus expected = validateTable(raw, img.size(), nullptr);
      (void)runTc(simpleCmd(TcCode::Validate, 8));
      if (expected == TableStatus::Ok) {
        CHECK(reason == AckReason::Accepted);
      } else {
        CHECK(reason == AckReason::ValidationFailed);
        LONGS_EQUAL(static_cast<int>(expected), detail);
      }
      raw[off] = keep;
      for (int i = 0; i < 4; ++i) raw[1492 + i] = static_cast<uint8_t>(crc_keep >> (24 - 8 * i));
    }
  }
  CHECK(runTc(simpleCmd(TcCode::Validate, 8)) > 0);  // the intact image validates again
  CHECK(reason == AckReason::Accepted);
  // The standby is what decodeTable gives, octet for octet.
  CoefficientTable decoded;
  CHECK(decodeTable(img.data(), img.size(), decoded) == TableStatus::Ok);
  CHECK(std::memcmp(&decoded, &comp.standbyTable(), sizeof decoded) == 0);
}

// UPL-007: an upset of the standby decoded table (what the switch installs) is found like one of
// the raw image: after validation by the ACTIVATE's pass, while pending by the next pass.
TEST(TableServiceSlices, StandbyUpsetsDetected) {
  const std::vector<uint8_t> img = makeImage(9);
  loadLargest(9, img);
  CHECK(svc.handle(simpleCmd(TcCode::Validate, 9), kT, comp, detail) == AckReason::Accepted);
  CoefficientTable& standby = comp.standbyTable();
  uint8_t* bytes = reinterpret_cast<uint8_t*>(&standby);
  bytes[1000] ^= 0x04u;
  CHECK(svc.handle(simpleCmd(TcCode::Activate, 9), kT, comp, detail) == AckReason::ModifiedAfterValidation);
  bytes[1000] ^= 0x04u;
  CHECK(svc.handle(simpleCmd(TcCode::Activate, 9), kT, comp, detail) == AckReason::Accepted);
  bytes[sizeof(CoefficientTable) - 1] ^= 0x80u;  // the last octet: the end of the pass
  for (int k = 1; k < 300; ++k) CHECK_FALSE(cycle(kT + 0.1 * k));
  CHECK_FALSE(comp.hasTable());
  TableEvent ev[TableService::kMaxEvents];
  const int n = svc.takeEvents(ev, TableService::kMaxEvents);
  int failed = 0;
  for (int i = 0; i < n; ++i) failed += ev[i].id == TableEventId::ActivationFailed ? 1 : 0;
  LONGS_EQUAL(1, failed);
  CHECK(svc.bufferState() == BufferState::Failed);
}

// UPL-006: with a commanded time earlier than one verification pass after the acknowledgement,
// the switch waits for the pass (the first boundary after it); the time check itself is against the
// epoch the ACTIVATE began at.
TEST(TableServiceSlices, SwitchWaitsForTheVerificationPass) {
  const std::vector<uint8_t> img = makeImage(10);
  loadLargest(10, img);
  CHECK(svc.handle(simpleCmd(TcCode::Validate, 10), kT, comp, detail) == AckReason::Accepted);
  TableCommand a = simpleCmd(TcCode::Activate, 10);
  a.activation = ActivationMode::AtTime;
  a.activate_at_gps_s = kT + 0.5;  // due after 5 cycles, verified after 51
  CHECK(svc.handle(a, kT, comp, detail) == AckReason::Accepted);
  int k = 1;
  while (!cycle(kT + 0.1 * k) && k < 500) ++k;
  LONGS_EQUAL(kVerifySlices + 1, k);
}
