// Host adapter: a recorded-telemetry file (a plain concatenation of CCSDS packets in arrival
// order, docs/icd/README.md) served through the on-board ports, with time gating for replay.
//
// Framing: each packet's length comes from its primary header. A header that cannot start a
// packet (version != 0 or an implausible length) is skipped byte by byte until one can; the
// skipped bytes are counted, never silently dropped. Demultiplexing by APID: star-sensor APIDs
// to the star port, the GPS APID to the GPS port, any other APID to the star port, where the
// codec rejects it (WrongApid) and the compensator counts it.
//
// Time gating (replay): a packet is delivered once the horizon has reached its time tag, so a
// cycle at epoch t sees what the board would have received by then. A packet without a readable
// time tag, or with one more than kMaxHoldS beyond the horizon (a corrupt or wrong time), is
// delivered in arrival order and left to the on-board checks.
#pragma once

#include <cstdint>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

#include "ports.hpp"

namespace lfe::hal::host {

struct StreamStats {
  uint64_t packets_read = 0;
  uint64_t packets_to_star_port = 0;
  uint64_t packets_to_gps_port = 0;
  uint64_t bytes_read = 0;
  uint64_t bytes_skipped = 0;    // resynchronisation: bytes that could not start a packet
  uint64_t truncated_tail = 0;   // a last packet cut short by the end of the file
};

class RecordedStream {
 public:
  static constexpr double kMaxHoldS = 10.0;
  static constexpr size_t kMaxPacketBytes = 4096;

  bool open(const std::string& path, std::string& error);
  // Time tag of the first packet that has one (without consuming anything); false if none.
  bool firstTime(double& t_s);
  void setHorizon(double t_s) { horizon_s_ = t_s; }
  // The file is read to its end and both queues are empty.
  bool exhausted();
  // Total bytes of the file (for progress reports).
  uint64_t fileBytes() const { return file_bytes_; }

  PortStatus popStar(uint8_t* buf, size_t capacity, size_t& length);
  PortStatus popGps(uint8_t* buf, size_t capacity, size_t& length);
  const StreamStats& stats() const { return stats_; }

 private:
  bool readPacket(std::vector<uint8_t>& out);  // next framed packet from the file
  bool hold();                                 // read the next packet into held_ if empty
  void fill();                                 // move deliverable packets to the queues
  PortStatus pop(std::deque<std::vector<uint8_t>>& q, uint8_t* buf, size_t capacity, size_t& length);

  std::ifstream file_;
  uint64_t file_bytes_ = 0;
  std::vector<uint8_t> window_;   // bytes read from the file, not yet framed
  size_t window_pos_ = 0;
  bool eof_ = false;
  bool has_held_ = false;
  std::vector<uint8_t> held_;
  double held_t_s_ = 0.0;
  bool held_timed_ = false;
  double horizon_s_ = 0.0;
  std::deque<std::vector<uint8_t>> star_q_;
  std::deque<std::vector<uint8_t>> gps_q_;
  StreamStats stats_;
};

class StreamStarPort final : public StarSensorPort {
 public:
  explicit StreamStarPort(RecordedStream& s) : s_(s) {}
  PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) override {
    return s_.popStar(buf, capacity, length);
  }

 private:
  RecordedStream& s_;
};

class StreamGpsPort final : public GpsPort {
 public:
  explicit StreamGpsPort(RecordedStream& s) : s_(s) {}
  PortStatus receive(uint8_t* buf, size_t capacity, size_t& length) override {
    return s_.popGps(buf, capacity, length);
  }

 private:
  RecordedStream& s_;
};

// TM to a file (a packet stream like the input), or nowhere when no path is given.
class FileTelemetrySink final : public TelemetrySink {
 public:
  bool open(const std::string& path, std::string& error);
  SendStatus send(const uint8_t* packet, size_t length) override;
  uint64_t packets() const { return packets_; }

 private:
  std::ofstream file_;
  bool open_ = false;
  uint64_t packets_ = 0;
};

// TM kept in memory (tests).
class MemoryTelemetrySink final : public TelemetrySink {
 public:
  SendStatus send(const uint8_t* packet, size_t length) override {
    packets.emplace_back(packet, packet + length);
    return SendStatus::SendOk;
  }
  std::vector<std::vector<uint8_t>> packets;
};

}  // namespace lfe::hal::host
