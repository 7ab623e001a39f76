// CCSDS Space Packet primary header and CUC access. See space_packet.hpp.
#include "codec/space_packet.hpp"

#include "codec/cuc.hpp"

#include "common/portability.hpp"

namespace lfe::hal {

bool writePrimaryHeader(uint8_t* buf, bool telecommand, uint16_t apid, uint16_t seq_count,
                        size_t total_bytes) {
  if (total_bytes < kPacketLengthBias || total_bytes > kMaxPacketBytes) return false;
  // version 000, packet type, secondary header flag 1, APID.
  const uint32_t word0 = ((telecommand ? 0x1u : 0x0u) << 12) | (0x1u << 11) |
                         (static_cast<uint32_t>(apid) & kApidMask);
  const uint32_t word1 = (static_cast<uint32_t>(kSeqFlagsUnsegmented) << 14) |
                         (static_cast<uint32_t>(seq_count) & kSeqCountMask);
  putU16(buf + 0, static_cast<uint16_t>(word0));
  putU16(buf + 2, static_cast<uint16_t>(word1));
  putU16(buf + 4, static_cast<uint16_t>(total_bytes - kPacketLengthBias));
  return true;
}

bool writeTmPrimaryHeader(uint8_t* buf, uint16_t apid, uint16_t seq_count, size_t total_bytes) {
  return writePrimaryHeader(buf, false, apid, seq_count, total_bytes);
}

bool parsePrimaryHeader(const uint8_t* buf, size_t len, PrimaryHeader& out) {
  if (buf == nullptr || len < kPrimaryHeaderBytes) return false;
  const uint16_t word0 = getU16(buf + 0);
  const uint16_t word1 = getU16(buf + 2);
  out.version = static_cast<uint8_t>(word0 >> 13);
  out.telecommand = ((word0 >> 12) & 0x1u) != 0u;
  out.has_secondary = ((word0 >> 11) & 0x1u) != 0u;
  out.apid = static_cast<uint16_t>(word0 & kApidMask);
  out.seq_flags = static_cast<uint8_t>(word1 >> 14);
  out.seq_count = static_cast<uint16_t>(word1 & kSeqCountMask);
  out.data_length = getU16(buf + 4);
  return true;
}

bool putCuc(uint8_t* buf, double t_s) {
  uint32_t coarse = 0u;
  uint32_t fine24 = 0u;
  if (!trySecondsToCuc(t_s, coarse, fine24)) return false;
  putU32(buf, coarse);
  putU24(buf + 4, fine24);
  return true;
}

double getCuc(const uint8_t* buf) { return cucToSeconds(getU32(buf), getU24(buf + 4)); }

bool peekPacket(const uint8_t* buf, size_t len, PacketInfo& info) {
  PrimaryHeader header{};
  if (!parsePrimaryHeader(buf, len, header)) return false;
  if (header.version != kPacketVersion) return false;
  info.apid = header.apid;
  info.telecommand = header.telecommand;
  info.has_secondary = header.has_secondary;
  info.seq_count = header.seq_count;
  info.total_bytes = static_cast<size_t>(header.data_length) + kPacketLengthBias;
  info.has_time = header.has_secondary && len >= kPayloadOffset;
  info.t_s = info.has_time ? getCuc(buf + kCucOffset) : 0.0;
  return true;
}

}  // namespace lfe::hal
