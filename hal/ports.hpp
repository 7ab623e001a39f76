// HAL ports: what the on-board component needs from the platform. Drivers implement them; the
// component never blocks on them and never sees an exception. Status enums, no heap.
// Host implementations (file-backed) live in hal/host/.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lfe::hal {

// The result of every port call. receive: Ok (one packet delivered into the caller's buffer),
// Empty (nothing (more) has arrived) or Error. send: Ok, Retry (the link is busy: not sent, the
// caller may try again) or Error. NvStorePort read / write: Ok or Error. Error: the driver failed
// (counted; the cycle goes on).
enum class PortStatus : uint8_t { Ok = 0, Empty = 1, Error = 2, Retry = 3 };

// One star-tracker bus (all three heads; the APID tells the head). Delivers whole packets as
// received, undecoded: checking is the codec's job, so every packet is counted in one place.
class StarSensorPort {
 public:
  virtual PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) = 0;

 protected:
  ~StarSensorPort() = default;
};

// The GPS receiver's navigation packets.
class GpsPort {
 public:
  virtual PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) = 0;

 protected:
  ~GpsPort() = default;
};

// Telemetry out (corrected attitude, diagnostics).
class TelemetrySink {
 public:
  virtual PortStatus send(const uint8_t* packet, size_t length) = 0;

 protected:
  ~TelemetrySink() = default;
};

// Telecommands for the on-board services (table service, APID 0x130): whole packets as received,
// undecoded (the codec checks them and every one is acknowledged).
class TelecommandPort {
 public:
  virtual PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) = 0;

 protected:
  ~TelecommandPort() = default;
};

// A small non-volatile store of kSlotCount independent slots of slotBytes() octets each (EEPROM,
// MRAM or a flash sector pair on the board; a file on the host). Reads and writes of a range of
// one slot; a write interrupted by a reset may leave that slot's range partly written, never the
// other slot (hal/store keeps one copy per slot, each CRC-protected, so one always survives).
class NvStorePort {
 public:
  static constexpr uint8_t kSlotCount = 2;
  virtual size_t slotBytes() const = 0;
  virtual PortStatus read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) = 0;
  virtual PortStatus write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) = 0;

 protected:
  ~NvStorePort() = default;
};

}  // namespace lfe::hal
