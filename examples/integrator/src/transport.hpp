// The example's transport: one fixed-capacity FIFO of whole packets per link, what a bus driver's
// receive ring or a downlink queue is on a board. Statically sized, no heap, no exceptions: the
// same code builds for the host and the Cortex-M7.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace integrator {

template <size_t Slots, size_t MaxBytes>
class PacketFifo {
 public:
  static constexpr size_t kMaxBytes = MaxBytes;

  // Appends one packet. False (and counted) when the FIFO is full or the packet longer than a slot.
  bool push(const uint8_t* packet, size_t length) {
    if (count_ == Slots || length > MaxBytes) {
      ++dropped_;
      return false;
    }
    const size_t slot = (first_ + count_) % Slots;
    std::memcpy(data_[slot], packet, length);
    length_[slot] = length;
    ++count_;
    return true;
  }

  // Takes the oldest packet into buf. False when empty; a packet longer than cap is taken, dropped
  // and counted (the caller sees false, too_long set).
  bool pop(uint8_t* buf, size_t cap, size_t& length, bool& too_long) {
    too_long = false;
    if (count_ == 0) return false;
    const size_t slot = first_;
    first_ = (first_ + 1) % Slots;
    --count_;
    if (length_[slot] > cap) {
      ++dropped_;
      too_long = true;
      return false;
    }
    std::memcpy(buf, data_[slot], length_[slot]);
    length = length_[slot];
    return true;
  }

  size_t size() const { return count_; }
  uint32_t dropped() const { return dropped_; }

 private:
  uint8_t data_[Slots][MaxBytes] = {};
  size_t length_[Slots] = {};
  size_t first_ = 0;
  size_t count_ = 0;
  uint32_t dropped_ = 0;
};

}  // namespace integrator
