// Two-copy non-volatile store of the active table: see table_store.hpp.
#include "store/table_store.hpp"

#include "codec/crc16.hpp"
#include "codec/space_packet.hpp"

#include "common/portability.hpp"

namespace lfe::hal {

// Reads the slot's record into scratch (the image) and checks header and CRC.
TableStore::SlotState TableStore::check(uint8_t slot, uint8_t* scratch, uint32_t& sequence,
                                        size_t& length) {
  uint8_t header[kStoreHeaderBytes];
  if (port_.slotBytes() < kStoreSlotBytes ||
      port_.read(slot, 0, header, sizeof header) != PortStatus::Ok) {
    return SlotState::Corrupt;
  }
  if (getU32(header) != kStoreMagic) {
    bool blank = true;  // erased (all 0x00 or all 0xFF): never written
    for (size_t i = 0; i < sizeof header; ++i) blank = blank && (header[i] == header[0]);
    return blank && (header[0] == 0x00u || header[0] == 0xFFu) ? SlotState::Empty : SlotState::Corrupt;
  }
  sequence = getU32(header + 4);
  length = getU16(header + 8);
  if (getU16(header + 10) != 0u || length > kMaxValidTableImageSize || length == 0u) return SlotState::Corrupt;
  uint8_t crc[2];
  if (port_.read(slot, kStoreHeaderBytes, scratch, length) != PortStatus::Ok ||
      port_.read(slot, kStoreHeaderBytes + length, crc, sizeof crc) != PortStatus::Ok) {
    return SlotState::Corrupt;
  }
  const uint16_t c = crc16Ccitt(scratch, length, crc16Ccitt(header, sizeof header));
  return c == getU16(crc) ? SlotState::Valid : SlotState::Corrupt;
}

StoreHealth TableStore::restore(TableService& service, Compensator& comp) {
  uint8_t* scratch = service.scratch();
  if (scratch == nullptr) return StoreHealth::NoValidCopy;  // not at start: refuse to overwrite
  SlotState state[NvStorePort::kSlotCount];
  uint32_t seq[NvStorePort::kSlotCount] = {0, 0};
  size_t len[NvStorePort::kSlotCount] = {0, 0};
  for (uint8_t s = 0; s < NvStorePort::kSlotCount; ++s) state[s] = check(s, scratch, seq[s], len[s]);
  // Newest first; a copy whose record is intact but whose table the decoder refuses is corrupt.
  const uint8_t first = (state[1] == SlotState::Valid &&
                         (state[0] != SlotState::Valid || seq[1] > seq[0])) ? 1u : 0u;
  const uint8_t order[2] = {first, static_cast<uint8_t>(first ^ 1u)};
  int restored = -1;
  for (uint8_t k = 0; k < 2u && restored < 0; ++k) {
    const uint8_t s = order[k];
    if (state[s] != SlotState::Valid) continue;
    if (check(s, scratch, seq[s], len[s]) == SlotState::Valid &&
        comp.installTable(scratch, len[s]) == TableStatus::Ok) {
      restored = s;
    } else {
      state[s] = SlotState::Corrupt;
    }
  }
  const bool any_corrupt = state[0] == SlotState::Corrupt || state[1] == SlotState::Corrupt;
  StoreHealth health = StoreHealth::Empty;
  if (restored >= 0) {
    newest_slot_ = static_cast<uint8_t>(restored);
    sequence_ = seq[restored];
    health = any_corrupt ? StoreHealth::OneCopyBad : StoreHealth::Ok;
    for (uint8_t s = 0; s < NvStorePort::kSlotCount; ++s) {
      if (state[s] == SlotState::Corrupt) service.postEvent(TableEventId::StoreCorrupt, s, 0, seq[s]);
    }
    service.postEvent(TableEventId::StoreRestored, newest_slot_, comp.table().table_id, sequence_);
  } else if (any_corrupt) {
    health = StoreHealth::NoValidCopy;
    sequence_ = seq[0] > seq[1] ? seq[0] : seq[1];
    newest_slot_ = seq[1] > seq[0] ? 1u : 0u;
    service.postEvent(TableEventId::StoreCorrupt, 2u, 0, 0);
  }
  service.setStoreHealth(health, sequence_);
  return health;
}

StoreHealth TableStore::save(const uint8_t* image, size_t length, uint16_t table_id,
                             TableService& service) {
  const uint8_t slot = static_cast<uint8_t>(newest_slot_ ^ 1u);
  const uint32_t seq = sequence_ + 1u;
  uint8_t header[kStoreHeaderBytes];
  putU32(header, kStoreMagic);
  putU32(header + 4, seq);
  putU16(header + 8, static_cast<uint16_t>(length));
  putU16(header + 10, 0u);
  uint8_t crc[2];
  putU16(crc, crc16Ccitt(image, length, crc16Ccitt(header, sizeof header)));
  // Header last: a save cut short before it leaves the slot's old record invalid, never a
  // header that vouches for half-written octets (the CRC would catch that too).
  const bool ok = length <= kMaxValidTableImageSize && port_.slotBytes() >= kStoreSlotBytes &&
                  port_.write(slot, kStoreHeaderBytes, image, length) == PortStatus::Ok &&
                  port_.write(slot, kStoreHeaderBytes + length, crc, sizeof crc) == PortStatus::Ok &&
                  port_.write(slot, 0, header, sizeof header) == PortStatus::Ok;
  if (!ok) {
    service.postEvent(TableEventId::StoreWriteFailed, slot, table_id, seq);
    service.setStoreHealth(StoreHealth::WriteFailed, sequence_);
    return StoreHealth::WriteFailed;
  }
  newest_slot_ = slot;
  sequence_ = seq;
  service.setStoreHealth(StoreHealth::Ok, sequence_);
  return StoreHealth::Ok;
}

}  // namespace lfe::hal
