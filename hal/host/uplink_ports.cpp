#include "host/uplink_ports.hpp"

#include <cstring>
#include <fstream>

#include "codec/space_packet.hpp"

namespace lfe::hal::host {
namespace {
bool inSlot(uint8_t slot, size_t offset, size_t length) {
  return slot < NvStorePort::kSlotCount && offset <= kStoreSlotBytes && length <= kStoreSlotBytes - offset;
}
}  // namespace

bool FileNvStore::open(const std::string& path, std::string& error) {
  path_ = path;
  std::ifstream probe(path, std::ios::binary | std::ios::ate);
  if (probe && static_cast<size_t>(probe.tellg()) == NvStorePort::kSlotCount * kStoreSlotBytes) return true;
  if (probe && probe.tellg() > 0) {
    error = "store '" + path + "' has the wrong size (expected " +
            std::to_string(NvStorePort::kSlotCount * kStoreSlotBytes) + " octets)";
    return false;
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  const std::vector<char> erased(NvStorePort::kSlotCount * kStoreSlotBytes, 0);
  f.write(erased.data(), static_cast<std::streamsize>(erased.size()));
  if (!f) {
    error = "cannot create store '" + path + "'";
    return false;
  }
  return true;
}

PortStatus FileNvStore::read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) {
  if (!inSlot(slot, offset, length)) return PortStatus::Error;
  std::ifstream f(path_, std::ios::binary);
  f.seekg(static_cast<std::streamoff>(slot * kStoreSlotBytes + offset));
  f.read(reinterpret_cast<char*>(buf), static_cast<std::streamsize>(length));
  return f ? PortStatus::Ok : PortStatus::Error;
}

PortStatus FileNvStore::write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) {
  if (!inSlot(slot, offset, length)) return PortStatus::Error;
  std::fstream f(path_, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(slot * kStoreSlotBytes + offset));
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
  f.flush();
  return f ? PortStatus::Ok : PortStatus::Error;
}

PortStatus MemoryNvStore::read(uint8_t slot, size_t offset, uint8_t* buf, size_t length) {
  if (!inSlot(slot, offset, length)) return PortStatus::Error;
  std::memcpy(buf, bytes.data() + slot * kStoreSlotBytes + offset, length);
  return PortStatus::Ok;
}

PortStatus MemoryNvStore::write(uint8_t slot, size_t offset, const uint8_t* data, size_t length) {
  if (!inSlot(slot, offset, length) || fail_writes) return PortStatus::Error;
  std::memcpy(bytes.data() + slot * kStoreSlotBytes + offset, data, length);
  return PortStatus::Ok;
}

bool TimedTelecommandPort::load(const std::vector<uint8_t>& stream, std::string& error) {
  size_t at = 0;
  while (at < stream.size()) {
    PacketInfo info{};
    if (!peekPacket(stream.data() + at, stream.size() - at, info) || info.total_bytes > stream.size() - at) {
      error = "telecommand stream: no whole CCSDS packet at octet " + std::to_string(at);
      return false;
    }
    add(stream.data() + at, info.total_bytes);
    at += info.total_bytes;
  }
  return true;
}

void TimedTelecommandPort::add(const uint8_t* packet, size_t length) {
  PacketInfo info{};
  const double t = peekPacket(packet, length, info) && info.has_time ? info.t_s : 0.0;
  packets_.push_back(Packet{t, std::vector<uint8_t>(packet, packet + length)});
}

PortStatus TimedTelecommandPort::receive(uint8_t* buf, size_t capacity, size_t& length) {
  if (next_ >= packets_.size() || packets_[next_].release_s > horizon_s_) return PortStatus::Empty;
  const std::vector<uint8_t>& p = packets_[next_++].bytes;
  length = p.size() < capacity ? p.size() : capacity;
  std::memcpy(buf, p.data(), length);
  return PortStatus::Ok;
}

}  // namespace lfe::hal::host
