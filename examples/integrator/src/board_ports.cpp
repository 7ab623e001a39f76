#include "board_ports.hpp"

#include <cstring>

namespace integrator {

bool RamNvStore::inRange(uint8_t slot, size_t offset, size_t length) const {
  return slot < kSlotCount && offset <= lfe::hal::kStoreSlotBytes &&
         length <= lfe::hal::kStoreSlotBytes - offset;
}

lfe::hal::PortStatus RamNvStore::read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) {
  if (!inRange(slot, offset, length)) return lfe::hal::PortStatus::Error;
  std::memcpy(buf, &cells_[slot][offset], length);
  return lfe::hal::PortStatus::Ok;
}

lfe::hal::PortStatus RamNvStore::write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) {
  if (!inRange(slot, offset, length)) return lfe::hal::PortStatus::Error;
  std::memcpy(&cells_[slot][offset], data, length);
  ++writes_;
  return lfe::hal::PortStatus::Ok;
}

}  // namespace integrator
