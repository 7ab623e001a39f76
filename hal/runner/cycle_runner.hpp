// The on-board cycle glue: drain the ports, decode with the one codec, feed the compensator,
// step it, encode and send TM. The same code runs on the board and in host replay.
// Requirement IDs: docs/design/runner.md (RUN-xxx).
#pragma once

#include <cstdint>

#include "codec/packets.hpp"
#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "ports.hpp"
#include "store/table_store.hpp"
#include "uplink/table_service.hpp"

namespace lfe::hal {

struct RunnerCounters {
  uint32_t port_errors;        // a port returned Error
  uint32_t drain_limit_hits;   // a port still had packets after kMaxPacketsPerPort (left for later)
  uint32_t tm_sent;
  uint32_t tm_retry;           // sink asked to retry: the packet is dropped and counted
  uint32_t tm_errors;
  uint32_t tm_encode_errors;   // an encoder refused a TM packet (not sent)
  uint32_t tc_received;        // telecommand packets drained (each one acknowledged)
};

class CycleRunner {
 public:
  // Bounded work per cycle: a port delivering more waits until the next cycle (nothing is lost).
  static constexpr int kMaxPacketsPerPort = config::kMaxPacketsPerPort;
  // Telecommands taken from the TC port per cycle (the rest wait in the port's queue): one, and
  // only when the previous one has completed (the table service works on one TC at a time, over
  // several cycles; docs/design/uplink.md "Bounded slices").
  static constexpr int kMaxTcPerCycle = 1;
  static constexpr size_t kMaxPacketBytes = kMaxMissionPacketBytes;  // star / GPS inputs (stack)

  CycleRunner(Compensator& compensator, StarSensorPort& star, GpsPort& gps, TelemetrySink& tm,
              uint32_t diagnostics_every_n_cycles);

  // One cycle at epoch t_s: drain, ingest, step, send attitude TM (and diagnostics TM every n).
  // With a table service, per cycle: the due activation (the only switch of the active table,
  // before the cycle's step), one slice of the TC in progress (acknowledged when it completes) or
  // else one new TC from the port, at most one dump segment, the table events.
  void runCycle(double t_s, CycleOutput& out);

  // Optional table service (docs/design/uplink.md): telecommands from tc, acknowledgement / event /
  // status / dump TM to the TM sink, the active table saved to store after each activation
  // (store may be null: no persistence).
  void attachTableService(TableService& service, TelecommandPort& tc, TableStore* store);

  const RunnerCounters& counters() const { return counters_; }

 private:
  template <typename Port, typename Handle>
  void drain(Port& port, Handle handle);
  void drainStar();
  void drainGps();
  void sendTm(const CycleOutput& out);
  void send(const uint8_t* packet, size_t length);
  void serviceTelecommands(double t_s);
  void takeTelecommand(double t_s, size_t len);
  void acknowledge(double t_s, uint16_t seq, uint8_t code, AckReason reason, uint8_t detail);
  void sendDumpSegment(double t_s, const DumpSegment& seg);
  void sendEvents(double t_s);

  Compensator& compensator_;
  StarSensorPort& star_;
  GpsPort& gps_;
  TelemetrySink& tm_;
  uint32_t diag_every_;
  uint32_t cycle_;
  uint16_t att_seq_;
  uint16_t diag_seq_;
  TableService* service_;
  TelecommandPort* tc_;
  TableStore* store_;
  uint16_t ack_seq_;
  uint16_t event_seq_;
  uint16_t status_seq_;
  uint16_t dump_seq_;
  RunnerCounters counters_;
  bool tc_held_;        // tc_buf_ holds the TC in progress (its LOAD segment is read from there)
  uint8_t tc_code_;     // its command code and sequence count, for the acknowledgement
  uint16_t tc_seq_;
  uint8_t tc_buf_[kMaxTcBytes];
};

}  // namespace lfe::hal
