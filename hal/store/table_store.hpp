// The active coefficient table in a non-volatile store (hal/ports.hpp NvStorePort), two copies.
// Requirement IDs: docs/design/uplink.md (UPL-010..013).
//
// Slot record (big-endian): magic "LFES" u32 | sequence u32 | image_length u16 | spare u16 (0) |
// the table image | CRC-16/CCITT-FALSE over all preceding octets of the record. A save writes
// the slot that does not hold the newest copy, with sequence = newest + 1, so an interrupted save
// leaves the previous copy intact. Restore takes the valid copy (record CRC, then the table
// decoder) with the highest sequence; a corrupt copy falls back to the other one; with neither
// the board runs without correction (kNoTable), and the health says so.
#pragma once

#include <cstddef>
#include <cstdint>

#include "compensator/compensator.hpp"
#include "ports.hpp"
#include "uplink/table_service.hpp"

namespace lfe::hal {

constexpr uint32_t kStoreMagic = 0x4C464553u;  // "LFES"
constexpr size_t kStoreHeaderBytes = 12;
constexpr size_t kStoreSlotBytes = kStoreHeaderBytes + kMaxValidTableImageSize + 2;  // 1510

class TableStore {
 public:
  explicit TableStore(NvStorePort& port) : port_(port), newest_slot_(0), sequence_(0) {}

  // At start, before any telecommand: installs the newest valid copy into comp (through the
  // service's idle buffer), posts store_restored / store_corrupt events, sets the service's store
  // health. Returns the health.
  StoreHealth restore(TableService& service, Compensator& comp);

  // After an activation: writes the image to the older slot. Posts store_write_failed on failure.
  StoreHealth save(const uint8_t* image, size_t length, uint16_t table_id, TableService& service);

  uint32_t sequence() const { return sequence_; }

 private:
  enum class SlotState : uint8_t { Valid, Empty, Corrupt };
  SlotState check(uint8_t slot, uint8_t* scratch, uint32_t& sequence, size_t& length);

  NvStorePort& port_;
  uint8_t newest_slot_;
  uint32_t sequence_;
};

}  // namespace lfe::hal
