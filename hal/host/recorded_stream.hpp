// Host adapter: a recorded-telemetry file (a plain concatenation of CCSDS packets in arrival
// order, docs/icd/README.md) served through the on-board ports, with time gating for replay.
//
// Framing: each packet's length comes from its primary header, and is trusted only when it
// equals the fixed size of the mission packet type its APID names, or, for another APID, when the
// frame's CRC-16 checks and the framer is not resynchronising (from a skipped byte until the next
// frame of a mission APID: a CRC-16 match alone is too weak there). A position that cannot start
// such a frame is skipped byte by byte until one can; the skipped bytes are counted (bytes_read = bytes_framed + bytes_skipped), never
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
//
// Memory: the file is read in large chunks into one contiguous window; a framed packet is a
// (file offset, length) span into it, never copied until a port hands it to its caller, and the
// window keeps every octet a waiting packet still refers to. The spans sit in one ring in arrival
// order that only grows while it fills up: no allocation per packet, memory bounded by the packets
// waiting for delivery plus one chunk.
#pragma once

#include <cstdint>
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
  void setHorizon(double t_s) {
    horizon_s_ = t_s;
    fill_needed_ = true;
  }
  // The file is read to its end and both queues are empty.
  bool exhausted();
  // Total bytes of the file (for progress reports).
  uint64_t fileBytes() const { return file_bytes_; }

  PortStatus popStar(uint8_t* buf, size_t capacity, size_t& length);
  PortStatus popGps(uint8_t* buf, size_t capacity, size_t& length);
  const StreamStats& stats() const { return stats_; }

 private:
  // A framed packet: a span of the window, in file offsets (stays valid when the window moves).
  struct Frame {
    uint64_t offset;  // file offset of its first octet
    double t_s;       // trusted time tag (timed only)
    uint32_t length;  // octets framed (less than the length field says for a truncated tail)
    bool gps;         // demultiplexed to the GPS port (else the star port)
    bool timed;       // time tag present and the CRC checks
  };

  bool readFrame(Frame& out);    // frame the next packet of the file (no copy)
  bool refill();                 // read the next chunk; false at end of file
  bool lookahead(size_t count);  // at least count packets pending (false at EOF)
  void fill();                   // deliver what the horizon allows to the ports
  void deliverFront();           // the first pending packet to its port
  PortStatus pop(bool gps, uint8_t* buf, size_t capacity, size_t& length);
  uint64_t oldestKept() const;   // first frame a port or the gating still needs
  Frame& frame(uint64_t seq) { return ring_[seq & ring_mask_]; }
  const uint8_t* at(uint64_t offset) const { return window_.data() + (offset - window_base_); }
  size_t pendingCount() const { return static_cast<size_t>(framed_ - delivered_); }

  std::ifstream file_;
  uint64_t file_bytes_ = 0;
  // window_[0, window_end_) holds the file's octets [window_base_, window_base_ + window_end_).
  std::vector<uint8_t> window_;
  size_t window_end_ = 0;
  uint64_t window_base_ = 0;
  uint64_t scan_ = 0;  // file offset of the first octet not yet framed
  bool eof_ = false;
  bool resyncing_ = false;  // the last octet looked at was skipped: only mission APIDs frame
  // Every framed packet in arrival order, numbered from 0, in a ring (a power of two, doubled
  // when full): [delivered_, framed_) is read ahead of delivery (one packet, or two while deciding
  // whether a far time tag starts a gap in the recording or is a single wrong tag); before
  // delivered_, the packets delivered to the ports. Each port takes its own packets in order from
  // its cursor; every packet of that port in [cursor, delivered_) is waiting (counted).
  std::vector<Frame> ring_;
  uint64_t ring_mask_ = 0;
  uint64_t framed_ = 0;
  uint64_t delivered_ = 0;
  uint64_t star_next_ = 0;
  uint64_t gps_next_ = 0;
  uint64_t star_waiting_ = 0;
  uint64_t gps_waiting_ = 0;
  double horizon_s_ = 0.0;
  // What may be delivered depends only on the horizon: after one fill() at a horizon, the ports'
  // further calls until the next setHorizon find nothing new to deliver and skip it.
  bool fill_needed_ = true;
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
  PortStatus send(const uint8_t* packet, size_t length) override;
  uint64_t packets() const { return packets_; }

 private:
  std::ofstream file_;
  bool open_ = false;
  uint64_t packets_ = 0;
};

// TM kept in memory (tests).
class MemoryTelemetrySink final : public TelemetrySink {
 public:
  PortStatus send(const uint8_t* packet, size_t length) override {
    packets.emplace_back(packet, packet + length);
    return PortStatus::Ok;
  }
  std::vector<std::vector<uint8_t>> packets;
};

}  // namespace lfe::hal::host
