// In-memory ports for the CycleRunner's telecommand path, shared by the uplink runner tests
// (test_uplink.cpp, test_uplink_runner_edges.cpp): a packet queue that serves as TC, star-sensor
// and GPS port, and a TM sink that decodes what the board sent (acks, events, dumps).
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/telecommands.hpp"
#include "ports.hpp"

namespace uplink_test {

using Packet = std::vector<uint8_t>;

struct Queue final : public lfe::hal::TelecommandPort, public lfe::hal::StarSensorPort, public lfe::hal::GpsPort {
  std::vector<Packet> q;
  size_t next = 0;
  int errors_before = 0;  // this many receive calls return Error first
  lfe::hal::PortStatus receive(uint8_t* buf, size_t cap, size_t& len) override {
    if (errors_before > 0) {
      --errors_before;
      return lfe::hal::PortStatus::Error;
    }
    if (next >= q.size()) return lfe::hal::PortStatus::Empty;
    const Packet& p = q[next++];
    len = p.size() < cap ? p.size() : cap;
    std::memcpy(buf, p.data(), len);
    return lfe::hal::PortStatus::Ok;
  }
};

struct Sink final : public lfe::hal::TelemetrySink {
  std::vector<Packet> tm;
  lfe::hal::PortStatus send(const uint8_t* p, size_t n) override {
    tm.emplace_back(p, p + n);
    return lfe::hal::PortStatus::Ok;
  }
  // Every TM packet the decoder T accepts, decoded.
  template <typename T, typename Decode>
  std::vector<T> decoded(Decode decode) const {
    std::vector<T> out;
    for (const Packet& p : tm) {
      T v{};
      if (decode(p.data(), p.size(), v) == lfe::Reject::None) out.push_back(v);
    }
    return out;
  }
  std::vector<lfe::hal::AckTm> acks() const { return decoded<lfe::hal::AckTm>(lfe::hal::decodeAckTm); }
  std::vector<lfe::hal::DumpTm> dumps() const { return decoded<lfe::hal::DumpTm>(lfe::hal::decodeDumpTm); }
  std::vector<lfe::TableEvent> events() const {
    std::vector<lfe::TableEvent> out;
    for (const lfe::hal::EventTm& e : decoded<lfe::hal::EventTm>(lfe::hal::decodeEventTm)) out.push_back(e.event);
    return out;
  }
  int count(lfe::TableEventId id) const {
    int n = 0;
    for (const lfe::TableEvent& e : events()) n += e.id == id ? 1 : 0;
    return n;
  }
};

}  // namespace uplink_test
