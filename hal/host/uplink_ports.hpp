// Host implementations of the uplink ports (hal/ports.hpp): the non-volatile store as a file (or
// memory, for tests) and a telecommand queue released by time. Host rules (may allocate at setup).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ports.hpp"
#include "store/table_store.hpp"

namespace lfe::hal::host {

// The store as one file of kSlotCount * kStoreSlotBytes octets: slot s at s * kStoreSlotBytes.
// A missing file is created erased (0x00). Each read/write opens, seeks and closes the file, so
// the file on disk is what a reset would find.
class FileNvStore final : public NvStorePort {
 public:
  bool open(const std::string& path, std::string& error);
  size_t slotBytes() const override { return kStoreSlotBytes; }
  PortStatus read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) override;
  PortStatus write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) override;

 private:
  std::string path_;
};

// The store in memory (tests): no allocation after construction.
class MemoryNvStore final : public NvStorePort {
 public:
  MemoryNvStore() { bytes.fill(0); }
  size_t slotBytes() const override { return kStoreSlotBytes; }
  PortStatus read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) override;
  PortStatus write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) override;
  std::array<uint8_t, NvStorePort::kSlotCount * kStoreSlotBytes> bytes;
  bool fail_writes = false;
};

// Telecommand packets with their release times (the CUC of each TC), delivered once the replay's
// horizon has reached them, in file order. The TC stream format: docs/icd/telecommands.md.
class TimedTelecommandPort final : public TelecommandPort {
 public:
  // Splits a TC stream (plain concatenation of TC packets) into packets; false with an error on a
  // framing error (a version other than 0 or a packet cut by the end of the file).
  bool load(const std::vector<uint8_t>& stream, std::string& error);
  void add(const uint8_t* packet, size_t length);  // tests
  void setHorizon(double t_s) { horizon_s_ = t_s; }
  PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) override;
  size_t pending() const { return packets_.size() - next_; }

 private:
  struct Packet {
    double release_s;
    std::vector<uint8_t> bytes;
  };
  std::vector<Packet> packets_;
  size_t next_ = 0;
  double horizon_s_ = 0.0;
};

}  // namespace lfe::hal::host
