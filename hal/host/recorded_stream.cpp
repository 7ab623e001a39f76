#include "host/recorded_stream.hpp"

#include <cstring>

#include "codec/crc16.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"

namespace lfe::hal::host {
namespace {

constexpr size_t kChunkBytes = 1u << 20;
constexpr size_t kPrimaryHeaderBytes = 6;

bool crcMatches(const uint8_t* p, size_t n) {
  if (n < kPrimaryHeaderBytes + 2) {
    return false;
  }
  const uint16_t stored = static_cast<uint16_t>((p[n - 2] << 8) | p[n - 1]);
  return crc16Ccitt(p, n - 2) == stored;
}

}  // namespace

bool RecordedStream::open(const std::string& path, std::string& error) {
  file_.open(path, std::ios::binary);
  if (!file_) {
    error = "cannot open recorded telemetry '" + path + "'";
    return false;
  }
  file_.seekg(0, std::ios::end);
  file_bytes_ = static_cast<uint64_t>(file_.tellg());
  file_.seekg(0, std::ios::beg);
  return true;
}

// Reads the next chunk behind the window's end. Octets before the oldest one a frame still
// refers to (pending, or waiting for its port) or that is not yet framed are dropped first, by
// moving the rest to the front; the window grows only when what must stay plus a chunk does not
// fit.
bool RecordedStream::refill() {
  if (eof_ || !file_.is_open()) {
    eof_ = true;
    return false;
  }
  const uint64_t oldest = oldestKept();
  const uint64_t keep = oldest < framed_ ? frame(oldest).offset : scan_;
  const size_t drop = static_cast<size_t>(keep - window_base_);
  if (drop > 0) {
    std::memmove(window_.data(), window_.data() + drop, window_end_ - drop);
    window_end_ -= drop;
    window_base_ = keep;
  }
  if (window_.size() < window_end_ + kChunkBytes) {
    window_.resize(window_end_ + kChunkBytes);
  }
  file_.read(reinterpret_cast<char*>(window_.data() + window_end_), static_cast<std::streamsize>(kChunkBytes));
  const size_t got = static_cast<size_t>(file_.gcount());
  window_end_ += got;
  stats_.bytes_read += got;
  if (got < kChunkBytes) {
    eof_ = true;
  }
  return got > 0;
}

bool RecordedStream::readFrame(Frame& out) {
  for (;;) {
    size_t avail = static_cast<size_t>(window_base_ + window_end_ - scan_);
    // Keep at least one maximum packet in the window.
    if (avail < kMaxPacketBytes && !eof_) {
      refill();
      avail = static_cast<size_t>(window_base_ + window_end_ - scan_);
    }
    if (avail == 0) {
      return false;
    }
    const uint8_t* p = at(scan_);
    out.offset = scan_;
    out.gps = false;
    if (avail < kPrimaryHeaderBytes) {
      out.length = static_cast<uint32_t>(avail);  // a header cut by the end of the file
      scan_ += avail;
      stats_.bytes_framed += avail;
      ++stats_.truncated_tail;
      return true;
    }
    const uint16_t apid = static_cast<uint16_t>(((p[0] & 0x07u) << 8) | p[1]);
    const size_t total = ((static_cast<size_t>(p[4]) << 8) | p[5]) + 7u;
    const size_t fixed = missionPacketBytes(apid);
    bool frame_ok = (p[0] >> 5) == 0;  // CCSDS version 0
    if (frame_ok && fixed != 0) {
      frame_ok = total == fixed;       // our packet types have one size each
    } else if (frame_ok) {
      // Another APID: only a complete frame whose CRC checks (a cut one cannot be told from noise),
      // and not while resynchronising: there a CRC-16 alone passes about one candidate position
      // in 65,536, and a false frame of up to 4 KiB would swallow the good packets inside it.
      frame_ok = !resyncing_ && total >= kPrimaryHeaderBytes + 2 && total <= kMaxPacketBytes &&
                 total <= avail && crcMatches(p, total);
    }
    if (!frame_ok) {
      ++scan_;  // cannot start a packet: resynchronise
      ++stats_.bytes_skipped;
      resyncing_ = true;
      continue;
    }
    resyncing_ = false;
    const size_t take = total <= avail ? total : avail;
    // A mission APID's frame (fixed != 0) is not checked against avail above: a packet cut by the
    // end of the file gets here (test_recorded_stream: truncated tail). cppcheck 2.10 misses that:
    // cppcheck-suppress knownConditionTrueFalse ; false positive, see the two lines above
    if (take < total) {
      ++stats_.truncated_tail;
    }
    out.length = static_cast<uint32_t>(take);
    scan_ += take;
    stats_.bytes_framed += take;
    return true;
  }
}

uint64_t RecordedStream::oldestKept() const {
  uint64_t oldest = delivered_;
  if (star_waiting_ != 0u && star_next_ < oldest) oldest = star_next_;
  if (gps_waiting_ != 0u && gps_next_ < oldest) oldest = gps_next_;
  return oldest;
}

bool RecordedStream::lookahead(size_t count) {
  while (pendingCount() < count) {
    Frame next{};
    if (!readFrame(next)) {
      return false;
    }
    ++stats_.packets_read;
    const uint8_t* p = at(next.offset);
    PacketInfo info{};
    const bool parsed = peekPacket(p, next.length, info);
    next.gps = parsed && info.apid == kApidGps;
    next.timed = parsed && info.has_time && crcMatches(p, next.length);
    next.t_s = next.timed ? info.t_s : 0.0;
    const uint64_t oldest = oldestKept();
    if (framed_ - oldest == ring_.size()) {  // full (or never used): double, keeping the numbering
      std::vector<Frame> bigger(ring_.empty() ? 1024u : 2u * ring_.size());
      const uint64_t mask = bigger.size() - 1u;
      for (uint64_t seq = oldest; seq < framed_; ++seq) bigger[seq & mask] = frame(seq);
      ring_.swap(bigger);
      ring_mask_ = mask;
    }
    frame(framed_) = next;
    ++framed_;
  }
  return true;
}

void RecordedStream::deliverFront() {
  const bool gps = frame(delivered_).gps;
  uint64_t& waiting = gps ? gps_waiting_ : star_waiting_;
  if (waiting == 0u) {
    uint64_t& next = gps ? gps_next_ : star_next_;
    next = delivered_;  // the port's cursor jumps over the other port's packets to this one
  }
  ++waiting;
  ++(gps ? stats_.packets_to_gps_port : stats_.packets_to_star_port);
  ++delivered_;
}

void RecordedStream::fill() {
  fill_needed_ = false;
  while (lookahead(1)) {
    const Frame& front = frame(delivered_);
    if (front.timed && front.t_s > horizon_s_) {
      if (front.t_s <= horizon_s_ + kGapS) {
        return;  // not yet received at this horizon
      }
      // Far ahead: a gap if the next packet confirms the new time, else a single wrong tag.
      if (lookahead(2)) {
        const Frame& after = frame(delivered_ + 1u);
        const Frame& far = frame(delivered_);
        if (after.timed && after.t_s >= far.t_s - kGapS && after.t_s <= far.t_s + kGapS) {
          return;
        }
      }
    }
    deliverFront();
  }
}

bool RecordedStream::firstTime(double& t_s) {
  while (lookahead(1)) {
    if (frame(delivered_).timed) {
      t_s = frame(delivered_).t_s;
      return true;
    }
    deliverFront();  // untimed or untrusted: queued for the first cycle
  }
  return false;
}

bool RecordedStream::nextTime(double& t_s) {
  if (star_waiting_ != 0u || gps_waiting_ != 0u || !lookahead(1) || !frame(delivered_).timed) {
    return false;
  }
  t_s = frame(delivered_).t_s;
  return true;
}

bool RecordedStream::exhausted() {
  lookahead(1);  // look ahead without delivering: the horizon decides delivery
  return eof_ && scan_ == window_base_ + window_end_ && pendingCount() == 0u && star_waiting_ == 0u &&
         gps_waiting_ == 0u;
}

PortStatus RecordedStream::pop(bool gps, uint8_t* buf, size_t capacity, size_t& length) {
  if (fill_needed_) {
    fill();
  }
  uint64_t& next = gps ? gps_next_ : star_next_;
  uint64_t& waiting = gps ? gps_waiting_ : star_waiting_;
  if (waiting == 0u) {
    return PortStatus::Empty;
  }
  while (frame(next).gps != gps) ++next;  // bounded: a waiting packet of this port lies ahead
  const Frame& f = frame(next);
  length = f.length < capacity ? f.length : capacity;
  std::memcpy(buf, at(f.offset), length);
  ++next;
  --waiting;
  return PortStatus::Ok;
}

PortStatus RecordedStream::popStar(uint8_t* buf, size_t capacity, size_t& length) {
  return pop(false, buf, capacity, length);
}

PortStatus RecordedStream::popGps(uint8_t* buf, size_t capacity, size_t& length) {
  return pop(true, buf, capacity, length);
}

bool FileTelemetrySink::open(const std::string& path, std::string& error) {
  file_.open(path, std::ios::binary | std::ios::trunc);
  if (!file_) {
    error = "cannot write telemetry '" + path + "'";
    return false;
  }
  open_ = true;
  return true;
}

PortStatus FileTelemetrySink::send(const uint8_t* packet, size_t length) {
  ++packets_;
  if (!open_) {
    return PortStatus::Ok;  // no file requested: TM is discarded
  }
  file_.write(reinterpret_cast<const char*>(packet), static_cast<std::streamsize>(length));
  return file_ ? PortStatus::Ok : PortStatus::Error;
}

}  // namespace lfe::hal::host
