// The integrator's side of hal/ports.hpp: each port over the example's transport (transport.hpp),
// and a non-volatile store in RAM. On a board these would wrap the bus drivers, the downlink
// queue and the EEPROM / MRAM driver; the libraries see only the port interfaces.
#pragma once

#include <cstddef>
#include <cstdint>

#include "codec/packets.hpp"
#include "codec/telecommands.hpp"
#include "ports.hpp"
#include "runner/cycle_runner.hpp"
#include "store/table_store.hpp"
#include "transport.hpp"

namespace integrator {

// The links of the example: star-tracker bus (three heads), GPS, telecommand uplink, TM downlink.
using InputLink = PacketFifo<32, lfe::hal::kMaxMissionPacketBytes>;
using UplinkLink = PacketFifo<8, lfe::hal::kMaxTcBytes>;
using DownlinkLink = PacketFifo<32, lfe::hal::kMaxDumpTmBytes>;

struct Links {
  InputLink star_bus;
  InputLink gps;
  UplinkLink uplink;
  DownlinkLink downlink;
};

// StarSensorPort, GpsPort and TelecommandPort share one signature; one adapter serves each, for
// its own interface. Empty when nothing has arrived; a packet too long for the caller's buffer is
// an Error (dropped: the runner counts it).
template <typename Port, typename Link>
class LinkReceiver final : public Port {
 public:
  explicit LinkReceiver(Link& link) : link_(link) {}
  lfe::hal::PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) override {
    bool too_long = false;
    if (link_.pop(buf, capacity, length, too_long)) return lfe::hal::PortStatus::Ok;
    return too_long ? lfe::hal::PortStatus::Error : lfe::hal::PortStatus::Empty;
  }

 private:
  Link& link_;
};

// TM onto the downlink queue; a full queue asks the runner to retry (it drops and counts).
class DownlinkSink final : public lfe::hal::TelemetrySink {
 public:
  explicit DownlinkSink(DownlinkLink& link) : link_(link) {}
  lfe::hal::PortStatus send(const uint8_t* packet, size_t length) override {
    return link_.push(packet, length) ? lfe::hal::PortStatus::Ok : lfe::hal::PortStatus::Retry;
  }

 private:
  DownlinkLink& link_;
};

// Two slots of RAM that outlive a "reboot" of the example (a board: EEPROM, MRAM, flash pair).
class RamNvStore final : public lfe::hal::NvStorePort {
 public:
  size_t slotBytes() const override { return lfe::hal::kStoreSlotBytes; }
  lfe::hal::PortStatus read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) override;
  lfe::hal::PortStatus write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) override;
  uint32_t writes() const { return writes_; }

 private:
  bool inRange(uint8_t slot, size_t offset, size_t length) const;
  uint8_t cells_[kSlotCount][lfe::hal::kStoreSlotBytes] = {};
  uint32_t writes_ = 0;
};

// One boot of the on-board software: the compensator, the table service and store, the ports and
// the cycle runner that joins them (hal/runner/cycle_runner.hpp).
struct Board {
  static constexpr uint32_t kDiagnosticsEvery = 10;  // diagnostics TM every 10 cycles (1 s)

  Board(Links& links, lfe::hal::NvStorePort& nv)
      : star(links.star_bus), gps(links.gps), telecommands(links.uplink), downlink(links.downlink),
        store(nv), runner(compensator, star, gps, downlink, kDiagnosticsEvery) {}

  lfe::Compensator compensator;
  lfe::TableService service;
  LinkReceiver<lfe::hal::StarSensorPort, InputLink> star;
  LinkReceiver<lfe::hal::GpsPort, InputLink> gps;
  LinkReceiver<lfe::hal::TelecommandPort, UplinkLink> telecommands;
  DownlinkSink downlink;
  lfe::hal::TableStore store;
  lfe::hal::CycleRunner runner;
};

}  // namespace integrator
