// The two-copy table store (hal/store): slot selection by sequence, every way a slot record can
// be corrupt (header, length, spare, CRC, a table the decoder refuses, a port read error), the
// refusals of save. Records written here octet by octet as table_store.hpp defines them.
// Requirement IDs: docs/design/uplink.md (UPL-010..013). In-memory port only (flight targets).
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/crc16.hpp"
#include "compensator/compensator.hpp"
#include "store/table_store.hpp"
#include "support/uplink_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace lfe;
using namespace lfe::hal;
using namespace uplink_test;

namespace {
// A store whose reads and writes can be made to fail: a read of slot s touching octets at or
// beyond fail_read_from[s]; the write number fail_write_at (0-based, counting every write call).
struct FaultyStore final : public NvStorePort {
  uint8_t bytes[kSlotCount][kStoreSlotBytes] = {};
  size_t slot_bytes = kStoreSlotBytes;
  size_t fail_read_from[kSlotCount] = {kStoreSlotBytes + 1u, kStoreSlotBytes + 1u};
  int fail_write_at = -1;
  int writes = 0;
  size_t slotBytes() const override { return slot_bytes; }
  PortStatus read(uint8_t s, size_t off, uint8_t* b, size_t n) override {
    if (s >= kSlotCount || off + n > kStoreSlotBytes || off + n > fail_read_from[s]) return PortStatus::Error;
    std::memcpy(b, &bytes[s][off], n);
    return PortStatus::Ok;
  }
  PortStatus write(uint8_t s, size_t off, const uint8_t* d, size_t n) override {
    if (writes++ == fail_write_at || s >= kSlotCount || off + n > kStoreSlotBytes) return PortStatus::Error;
    std::memcpy(&bytes[s][off], d, n);
    return PortStatus::Ok;
  }
  // A record as table_store.hpp lays it out; the CRC over what is written (fields as given).
  void record(uint8_t s, uint32_t seq, const std::vector<uint8_t>& img, uint16_t spare = 0,
              uint32_t magic = kStoreMagic) {
    uint8_t* p = bytes[s];
    auto u32 = [](uint8_t* q, uint32_t v) {
      for (int i = 0; i < 4; ++i) q[i] = static_cast<uint8_t>(v >> (24 - 8 * i));
    };
    u32(p, magic);
    u32(p + 4, seq);
    p[8] = static_cast<uint8_t>(img.size() >> 8);
    p[9] = static_cast<uint8_t>(img.size() & 0xFFu);
    p[10] = static_cast<uint8_t>(spare >> 8);
    p[11] = static_cast<uint8_t>(spare & 0xFFu);
    std::memcpy(p + kStoreHeaderBytes, img.data(), img.size());
    const uint16_t crc = crc16Ccitt(p, kStoreHeaderBytes + img.size());
    p[kStoreHeaderBytes + img.size()] = static_cast<uint8_t>(crc >> 8);
    p[kStoreHeaderBytes + img.size() + 1u] = static_cast<uint8_t>(crc & 0xFFu);
  }
};

struct Restored {
  StoreHealth health;
  uint16_t table_id;  // 0: none
  std::vector<TableEvent> events;
  TableServiceStatus status;
};

Restored restoreFrom(FaultyStore& nv, TableStore* keep = nullptr) {
  TableStore local(nv);
  TableStore& store = keep != nullptr ? *keep : local;
  TableService svc;
  Compensator comp;
  Restored r{store.restore(svc, comp), 0, {}, {}};
  r.table_id = comp.hasTable() ? comp.table().table_id : 0u;
  TableEvent ev[TableService::kMaxEvents];
  const int n = svc.takeEvents(ev, TableService::kMaxEvents);
  r.events.assign(ev, ev + n);
  r.status = svc.status(comp);
  return r;
}

int count(const Restored& r, TableEventId id, int detail = -1) {
  int n = 0;
  for (const TableEvent& e : r.events) n += e.id == id && (detail < 0 || e.detail == detail) ? 1 : 0;
  return n;
}
}  // namespace

TEST_GROUP(TableStore){};

// UPL-011: the valid copy with the higher sequence is restored, whichever slot holds it.
TEST(TableStore, NewestValidCopyWins) {
  const std::vector<uint8_t> a = makeImage(21), b = makeImage(22);
  for (int newer = 0; newer < 2; ++newer) {
    FaultyStore nv;
    nv.record(static_cast<uint8_t>(newer), 9, b);
    nv.record(static_cast<uint8_t>(newer ^ 1), 8, a);
    const Restored r = restoreFrom(nv);
    CHECK(r.health == StoreHealth::Ok);
    LONGS_EQUAL(22, r.table_id);
    LONGS_EQUAL(1, count(r, TableEventId::StoreRestored, newer));
    LONGS_EQUAL(0, count(r, TableEventId::StoreCorrupt));
    LONGS_EQUAL(9, r.status.store_sequence);
  }
  FaultyStore only1;  // slot 0 erased, slot 1 valid
  only1.record(1, 4, a);
  const Restored r = restoreFrom(only1);
  CHECK(r.health == StoreHealth::Ok);
  LONGS_EQUAL(21, r.table_id);
}

// UPL-010: erased slots (all 0x00 or all 0xFF) are empty, not corrupt; a uniform header of any
// other value, or a non-uniform one without the magic, is corrupt.
TEST(TableStore, ErasedIsEmptyOtherHeadersCorrupt) {
  FaultyStore zeros;
  CHECK(restoreFrom(zeros).health == StoreHealth::Empty);
  FaultyStore ones;
  std::memset(ones.bytes, 0xFF, sizeof ones.bytes);
  const Restored r1 = restoreFrom(ones);
  CHECK(r1.health == StoreHealth::Empty);
  CHECK(r1.events.empty());
  CHECK(StoreHealth::Empty == r1.status.store_status);
  FaultyStore uniform;
  std::memset(uniform.bytes[0], 0x55, kStoreHeaderBytes);
  const Restored r2 = restoreFrom(uniform);
  CHECK(r2.health == StoreHealth::NoValidCopy);
  LONGS_EQUAL(1, count(r2, TableEventId::StoreCorrupt, 2));
  FaultyStore noMagic;
  noMagic.record(1, 3, makeImage(21), 0, 0x4C464554u);  // "LFET"
  CHECK(restoreFrom(noMagic).health == StoreHealth::NoValidCopy);
  FaultyStore almostErased;  // first octet 0x00, one other octet not
  almostErased.bytes[0][7] = 0x01u;
  CHECK(restoreFrom(almostErased).health == StoreHealth::NoValidCopy);
}

// UPL-012: a copy with a bad header field, a bad CRC, or an intact record holding a table the
// decoder refuses is corrupt: restore falls back to the other copy (one_copy_bad, store_corrupt
// for the slot with its sequence).
TEST(TableStore, CorruptNewestFallsBackToOlder) {
  const std::vector<uint8_t> older = makeImage(21), newer = makeImage(22);
  std::vector<uint8_t> refused = newer;
  refused[refused.size() - 1] ^= 0x01u;  // the table's own CRC-32: the record CRC still matches
  enum Defect { Spare, LengthZero, LengthTooLong, RecordCrc, TableRefused };
  for (int d = Spare; d <= TableRefused; ++d) {
    FaultyStore nv;
    nv.record(1, 6, older);
    nv.record(0, 7, d == TableRefused ? refused : newer, d == Spare ? 1u : 0u);
    if (d == LengthZero) nv.bytes[0][8] = nv.bytes[0][9] = 0u;
    if (d == LengthTooLong) {
      nv.bytes[0][8] = static_cast<uint8_t>((kMaxTableImageSize + 1u) >> 8);
      nv.bytes[0][9] = static_cast<uint8_t>((kMaxTableImageSize + 1u) & 0xFFu);
    }
    if (d == RecordCrc) nv.bytes[0][kStoreHeaderBytes + 100] ^= 0x20u;
    const Restored r = restoreFrom(nv);
    CHECK_TEXT(r.health == StoreHealth::OneCopyBad, "defect not detected");
    LONGS_EQUAL(21, r.table_id);
    LONGS_EQUAL(1, count(r, TableEventId::StoreCorrupt, 0));
    LONGS_EQUAL(1, count(r, TableEventId::StoreRestored, 1));
    LONGS_EQUAL(6, r.status.store_sequence);
  }
}

// A port read error (header, image or CRC octets) makes that copy corrupt like a bad record.
TEST(TableStore, ReadErrorsAreCorrupt) {
  const std::vector<uint8_t> img = makeImage(21);
  const size_t fail_from[] = {1u, kStoreHeaderBytes + 1u, kStoreHeaderBytes + img.size() + 1u};
  for (size_t from : fail_from) {
    FaultyStore nv;
    nv.record(0, 2, img);
    nv.fail_read_from[0] = from;
    const Restored r = restoreFrom(nv);
    CHECK(r.health == StoreHealth::NoValidCopy);
    LONGS_EQUAL(0, r.table_id);
    LONGS_EQUAL(1, count(r, TableEventId::StoreCorrupt, 2));
  }
  FaultyStore small;  // a port with slots smaller than a record: nothing is trusted or written
  small.record(0, 2, img);
  small.slot_bytes = kStoreSlotBytes - 1u;
  TableStore store(small);
  const Restored r = restoreFrom(small, &store);
  CHECK(r.health == StoreHealth::NoValidCopy);
  TableService svc;
  CHECK(store.save(img.data(), img.size(), 21, svc) == StoreHealth::WriteFailed);
  LONGS_EQUAL(0, small.writes);
}

// UPL-013: neither copy valid: no correction, the health and the sequence are the newest
// corrupt copy's (the next save goes to the other slot with sequence + 1).
TEST(TableStore, NoValidCopyKeepsNewestSequence) {
  const std::vector<uint8_t> img = makeImage(21);
  FaultyStore nv;
  nv.record(0, 4, img);
  nv.record(1, 5, img);
  nv.bytes[0][kStoreHeaderBytes + 10] ^= 0x01u;
  nv.bytes[1][kStoreHeaderBytes + 10] ^= 0x01u;
  TableStore store(nv);
  const Restored r = restoreFrom(nv, &store);
  CHECK(r.health == StoreHealth::NoValidCopy);
  LONGS_EQUAL(5, store.sequence());
  LONGS_EQUAL(5, r.status.store_sequence);
  TableService svc;
  CHECK(store.save(img.data(), img.size(), 21, svc) == StoreHealth::Ok);
  LONGS_EQUAL(6, store.sequence());
  const Restored again = restoreFrom(nv);  // slot 0 rewritten with 6, slot 1 still corrupt
  CHECK(again.health == StoreHealth::OneCopyBad);
  LONGS_EQUAL(1, count(again, TableEventId::StoreRestored, 0));
  LONGS_EQUAL(1, count(again, TableEventId::StoreCorrupt, 1));
}

// Restore only into an idle service (its buffer is the scratch): refused otherwise, no install.
TEST(TableStore, RestoreRefusedWhileBufferInUse) {
  FaultyStore nv;
  const std::vector<uint8_t> img = makeImage(21);
  nv.record(0, 1, img);
  TableStore store(nv);
  TableService svc;
  Compensator comp;
  uint8_t detail = 0;
  CHECK(svc.handle(loadCmd(21, img, 0, 64), 1400001000.0, comp, detail) == AckReason::Accepted);
  CHECK(store.restore(svc, comp) == StoreHealth::NoValidCopy);
  CHECK_FALSE(comp.hasTable());
  LONGS_EQUAL(64, svc.status(comp).inactive_bytes_loaded);  // the upload untouched
}

// Save refusals: an image longer than a slot holds, and a write error at each of the three writes
// (image, CRC, header): store_write_failed, health write_failed, the sequence unchanged, and the
// previous copy still restores.
TEST(TableStore, SaveFailuresKeepPreviousCopy) {
  const std::vector<uint8_t> first = makeImage(21), second = makeImage(22);
  for (int at = 0; at < 3; ++at) {
    FaultyStore nv;
    TableStore store(nv);
    TableService svc;
    CHECK(store.save(first.data(), first.size(), 21, svc) == StoreHealth::Ok);  // slot 1, seq 1
    nv.fail_write_at = nv.writes + at;
    CHECK(store.save(second.data(), second.size(), 22, svc) == StoreHealth::WriteFailed);
    LONGS_EQUAL(1, store.sequence());
    TableEvent ev[TableService::kMaxEvents];
    LONGS_EQUAL(1, svc.takeEvents(ev, TableService::kMaxEvents));
    CHECK(ev[0].id == TableEventId::StoreWriteFailed);
    LONGS_EQUAL(0, ev[0].detail);  // the slot it tried
    LONGS_EQUAL(22, ev[0].table_id);
    LONGS_EQUAL(2, ev[0].aux);
    const Compensator none;
    CHECK(StoreHealth::WriteFailed == svc.status(none).store_status);
    const Restored r = restoreFrom(nv);
    LONGS_EQUAL(21, r.table_id);
    // A failure before the header leaves slot 0 erased apart from image/CRC octets: empty header.
    CHECK(r.health == StoreHealth::Ok);
  }
  FaultyStore nv;
  TableStore store(nv);
  TableService svc;
  std::vector<uint8_t> huge(kMaxTableImageSize + 1u, 0u);
  CHECK(store.save(huge.data(), huge.size(), 9, svc) == StoreHealth::WriteFailed);
  LONGS_EQUAL(0, nv.writes);
  LONGS_EQUAL(0, store.sequence());
}
