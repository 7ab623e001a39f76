// Shared framing of hal/codec: see frame.hpp.
#include "codec/frame.hpp"

#include "codec/crc16.hpp"
#include "codec/space_packet.hpp"

#include "common/portability.hpp"

namespace lfe::hal {

Reject checkFrame(const uint8_t* buf, size_t len, bool telecommand, uint16_t apid_first,
                  uint16_t apid_last, size_t min_bytes, size_t max_bytes, uint16_t& apid_out) {
  PrimaryHeader header{};
  if (buf == nullptr || !parsePrimaryHeader(buf, len, header)) return Reject::Truncated;  // 1
  if (header.version != kPacketVersion || header.telecommand != telecommand ||
      !header.has_secondary || header.seq_flags != kSeqFlagsUnsegmented) {
    return Reject::BadHeader;  // 2
  }
  if (header.apid < apid_first || header.apid > apid_last) return Reject::WrongApid;  // 3
  const size_t total = static_cast<size_t>(header.data_length) + kPacketLengthBias;
  if (total < min_bytes || total > max_bytes) return Reject::LengthMismatch;  // 4
  if (len < total) return Reject::Truncated;       // 5
  if (len > total) return Reject::LengthMismatch;  // 5
  const size_t crc_offset = total - kCrcBytes;
  if (crc16Ccitt(buf, crc_offset) != getU16(buf + crc_offset)) return Reject::BadCrc;  // 6
  apid_out = header.apid;
  return Reject::None;
}

bool beginPacket(uint8_t* buf, size_t cap, size_t total_bytes, uint16_t apid, uint16_t seq_count,
                 double t_s, bool telecommand) {
  if (buf == nullptr || cap < total_bytes) return false;
  if (!putCuc(buf + kCucOffset, t_s)) return false;
  return writePrimaryHeader(buf, telecommand, apid, seq_count, total_bytes);
}

size_t finishPacket(uint8_t* buf, size_t total_bytes) {
  const size_t crc_offset = total_bytes - kCrcBytes;
  putU16(buf + crc_offset, crc16Ccitt(buf, crc_offset));
  return total_bytes;
}

}  // namespace lfe::hal
