#include "host/recorded_stream.hpp"

#include <cstring>

#include "codec/crc16.hpp"
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"

namespace lfe::hal::host {
namespace {

constexpr size_t kChunkBytes = 1u << 20;
constexpr size_t kPrimaryHeaderBytes = 6;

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

namespace {

bool crcMatches(const uint8_t* p, size_t n) {
  if (n < kPrimaryHeaderBytes + 2) {
    return false;
  }
  const uint16_t stored = static_cast<uint16_t>((p[n - 2] << 8) | p[n - 1]);
  return crc16Ccitt(p, n - 2) == stored;
}

}  // namespace

bool RecordedStream::readPacket(std::vector<uint8_t>& out) {
  for (;;) {
    // Keep at least one maximum packet in the window.
    if (!eof_ && window_.size() - window_pos_ < kMaxPacketBytes) {
      if (window_pos_ > 0) {
        window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(window_pos_));
        window_pos_ = 0;
      }
      const size_t old = window_.size();
      window_.resize(old + kChunkBytes);
      file_.read(reinterpret_cast<char*>(window_.data() + old), static_cast<std::streamsize>(kChunkBytes));
      const size_t got = static_cast<size_t>(file_.gcount());
      window_.resize(old + got);
      stats_.bytes_read += got;
      if (got < kChunkBytes) {
        eof_ = true;
      }
    }
    const size_t avail = window_.size() - window_pos_;
    if (avail == 0) {
      return false;
    }
    const uint8_t* p = window_.data() + window_pos_;
    if (avail < kPrimaryHeaderBytes) {
      out.assign(p, p + avail);  // a header cut by the end of the file
      window_pos_ += avail;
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
      // Another APID: only a complete frame whose CRC checks (a cut one cannot be told from noise).
      frame_ok = total >= kPrimaryHeaderBytes + 2 && total <= kMaxPacketBytes && total <= avail &&
                 crcMatches(p, total);
    }
    if (!frame_ok) {
      ++window_pos_;  // cannot start a packet: resynchronise
      ++stats_.bytes_skipped;
      continue;
    }
    const size_t take = total <= avail ? total : avail;
    if (take < total) {
      ++stats_.truncated_tail;
    }
    out.assign(p, p + take);
    window_pos_ += take;
    stats_.bytes_framed += take;
    return true;
  }
}

bool RecordedStream::lookahead(size_t count) {
  while (pending_.size() < count) {
    Pending next;
    if (!readPacket(next.bytes)) {
      return false;
    }
    ++stats_.packets_read;
    PacketInfo info{};
    next.timed = peekPacket(next.bytes.data(), next.bytes.size(), info) && info.has_time &&
                 crcMatches(next.bytes.data(), next.bytes.size());
    next.t_s = next.timed ? info.t_s : 0.0;
    pending_.push_back(std::move(next));
  }
  return true;
}

void RecordedStream::deliverFront() {
  Pending& front = pending_.front();
  PacketInfo info{};
  const bool parsed = peekPacket(front.bytes.data(), front.bytes.size(), info);
  if (parsed && info.apid == kApidGps) {
    gps_q_.push_back(std::move(front.bytes));
    ++stats_.packets_to_gps_port;
  } else {
    star_q_.push_back(std::move(front.bytes));
    ++stats_.packets_to_star_port;
  }
  pending_.pop_front();
}

void RecordedStream::fill() {
  while (lookahead(1)) {
    const Pending& front = pending_.front();
    if (front.timed && front.t_s > horizon_s_) {
      if (front.t_s <= horizon_s_ + kGapS) {
        return;  // not yet received at this horizon
      }
      // Far ahead: a gap if the next packet confirms the new time, else a single wrong tag.
      const bool confirmed = lookahead(2) && pending_[1].timed &&
                             pending_[1].t_s >= pending_[0].t_s - kGapS &&
                             pending_[1].t_s <= pending_[0].t_s + kGapS;
      if (confirmed) {
        return;
      }
    }
    deliverFront();
  }
}

bool RecordedStream::firstTime(double& t_s) {
  while (lookahead(1)) {
    if (pending_.front().timed) {
      t_s = pending_.front().t_s;
      return true;
    }
    deliverFront();  // untimed or untrusted: queued for the first cycle
  }
  return false;
}

bool RecordedStream::nextTime(double& t_s) {
  if (!star_q_.empty() || !gps_q_.empty() || !lookahead(1) || !pending_.front().timed) {
    return false;
  }
  t_s = pending_.front().t_s;
  return true;
}

bool RecordedStream::exhausted() {
  lookahead(1);  // look ahead without delivering: the horizon decides delivery
  return eof_ && window_pos_ == window_.size() && pending_.empty() && star_q_.empty() && gps_q_.empty();
}

PortStatus RecordedStream::pop(std::deque<std::vector<uint8_t>>& q, uint8_t* buf, size_t capacity,
                               size_t& length) {
  fill();
  if (q.empty()) {
    return PortStatus::Empty;
  }
  std::vector<uint8_t>& front = q.front();
  length = front.size() < capacity ? front.size() : capacity;
  std::memcpy(buf, front.data(), length);
  q.pop_front();
  return PortStatus::Ok;
}

PortStatus RecordedStream::popStar(uint8_t* buf, size_t capacity, size_t& length) {
  return pop(star_q_, buf, capacity, length);
}

PortStatus RecordedStream::popGps(uint8_t* buf, size_t capacity, size_t& length) {
  return pop(gps_q_, buf, capacity, length);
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

SendStatus FileTelemetrySink::send(const uint8_t* packet, size_t length) {
  ++packets_;
  if (!open_) {
    return SendStatus::SendOk;  // no file requested: TM is discarded
  }
  file_.write(reinterpret_cast<const char*>(packet), static_cast<std::streamsize>(length));
  return file_ ? SendStatus::SendOk : SendStatus::Error;
}

}  // namespace lfe::hal::host
