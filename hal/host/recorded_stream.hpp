// Host adapter: a recorded-telemetry file (a plain concatenation of CCSDS packets in arrival
// order, docs/icd/README.md) served through the on-board ports, with time gating for replay.
//
// Framing: each packet's length comes from its primary header, and is trusted only when it
// equals the fixed size of the mission packet type its APID names, or, for another APID, when the
// frame's CRC-16 checks. A position that cannot start such a frame is skipped byte by byte until
// one can; the skipped bytes are counted (bytes_read = bytes_framed + bytes_skipped), never
// silently dropped. A last frame cut by the end of the file is delivered (the codec then rejects
// it as truncated). Demultiplexing by APID: star-sensor APIDs to the star port, the GPS APID to
// the GPS port, any other APID to the star port, where the codec rejects it (WrongApid) and the
// compensator counts it.
//
// Time gating (replay): a packet is delivered once the horizon has reached its time tag, so a
// cycle at epoch t sees what the board would have received by then. Only a tag whose packet's
// CRC checks is trusted for this; a packet with a bad CRC or no tag is delivered in arrival order
// and left to the codec. A trusted tag more than kGapS beyond the horizon is either a gap in the
// recording (the packet after it is trusted and within kGapS of it: it waits, and the replay
// jumps its epochs forward, see nextTime) or a single wrong tag (delivered at once, so the
// board's own time checks reject it).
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
  uint64_t bytes_framed = 0;     // bytes inside delivered frames
  uint64_t bytes_skipped = 0;    // resynchronisation: bytes that could not start a packet
  uint64_t truncated_tail = 0;   // a last packet cut short by the end of the file
};

class RecordedStream {
 public:
  static constexpr size_t kMaxPacketBytes = 4096;
  static constexpr double kGapS = 10.0;

  bool open(const std::string& path, std::string& error);
  // Time tag of the first packet with a trusted one; packets before it stay queued for the first
  // cycle. False if the file has none.
  bool firstTime(double& t_s);
  // The trusted time tag of the next packet not yet delivered, when the ports' queues are empty:
  // where a replay resumes after a gap. False otherwise.
  bool nextTime(double& t_s);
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
  bool lookahead(size_t count);                // at least count packets pending (false at EOF)
  void fill();                                 // move deliverable packets to the queues
  void deliverFront();                         // the first pending packet to its port's queue
  PortStatus pop(std::deque<std::vector<uint8_t>>& q, uint8_t* buf, size_t capacity, size_t& length);

  std::ifstream file_;
  uint64_t file_bytes_ = 0;
  std::vector<uint8_t> window_;   // bytes read from the file, not yet framed
  size_t window_pos_ = 0;
  bool eof_ = false;
  // Framed packets read ahead of delivery (one, or two while deciding whether a far time tag
  // starts a gap in the recording or is a single wrong tag).
  struct Pending {
    std::vector<uint8_t> bytes;
    bool timed;  // time tag present and the CRC checks
    double t_s;
  };
  std::deque<Pending> pending_;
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
