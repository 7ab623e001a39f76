#include "host/recorded_stream.hpp"

#include <cstring>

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
      ++stats_.truncated_tail;
      return true;
    }
    const bool version_ok = (p[0] >> 5) == 0;
    const size_t total = ((static_cast<size_t>(p[4]) << 8) | p[5]) + 7u;
    if (!version_ok || total < kPrimaryHeaderBytes + 2 || total > kMaxPacketBytes) {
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
    return true;
  }
}

bool RecordedStream::hold() {
  if (has_held_) {
    return true;
  }
  if (!readPacket(held_)) {
    return false;
  }
  has_held_ = true;
  ++stats_.packets_read;
  PacketInfo info{};
  held_timed_ = peekPacket(held_.data(), held_.size(), info) && info.has_time;
  held_t_s_ = held_timed_ ? info.t_s : 0.0;
  return true;
}

void RecordedStream::fill() {
  for (;;) {
    if (!hold()) {
      return;
    }
    if (held_timed_ && held_t_s_ > horizon_s_ && held_t_s_ <= horizon_s_ + kMaxHoldS) {
      return;  // not yet received at this horizon
    }
    PacketInfo info{};
    const bool parsed = peekPacket(held_.data(), held_.size(), info);
    if (parsed && info.apid == kApidGps) {
      gps_q_.push_back(std::move(held_));
      ++stats_.packets_to_gps_port;
    } else {
      star_q_.push_back(std::move(held_));
      ++stats_.packets_to_star_port;
    }
    held_.clear();
    has_held_ = false;
  }
}

bool RecordedStream::firstTime(double& t_s) {
  // Peek through the window without consuming: frame from a private cursor.
  const size_t saved = window_pos_;
  const uint64_t skipped = stats_.bytes_skipped;
  const uint64_t truncated = stats_.truncated_tail;
  std::vector<uint8_t> pkt;
  bool found = false;
  for (int i = 0; i < 1000 && readPacket(pkt); ++i) {
    PacketInfo info{};
    if (peekPacket(pkt.data(), pkt.size(), info) && info.has_time) {
      t_s = info.t_s;
      found = true;
      break;
    }
  }
  // The window still holds everything read (the first chunk is 1 MiB): rewind the cursor.
  window_pos_ = saved;
  stats_.bytes_skipped = skipped;
  stats_.truncated_tail = truncated;
  return found;
}

bool RecordedStream::exhausted() {
  hold();  // look ahead without delivering: the horizon decides delivery
  return eof_ && window_pos_ == window_.size() && !has_held_ && star_q_.empty() && gps_q_.empty();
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
