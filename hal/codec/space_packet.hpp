// CCSDS Space Packet (CCSDS 133.0-B-2) framing common to every packet of this mission, and the
// big-endian field helpers (docs/icd/README.md).
//
// Primary header, 6 octets, big-endian (bit 0 = most significant bit of octet 0):
//   bits  0- 2  packet version number       = 000
//   bit   3     packet type                 = 0 telemetry, 1 telecommand
//   bit   4     secondary header flag       = 1 (every packet of this mission carries the CUC)
//   bits  5-15  APID (11 bits)
//   bits 16-17  sequence flags              = 11 (unsegmented)
//   bits 18-31  packet sequence count (14 bits, wraps 16383 -> 0)
//   bits 32-47  packet data length          = total packet octets - 7
// Secondary header: the 7-octet CUC time (codec/cuc.hpp) at offset 6. Mission convention: every
// packet with the secondary header flag set starts its secondary header with this CUC.
// Packet error control: CRC-16/CCITT-FALSE (codec/crc16.hpp) over all preceding octets, in the
// last 2 octets.
//
// Doubles go on the wire as their IEEE-754 binary64 bit pattern, most significant octet first;
// the helpers copy the bits through a uint64 with memcpy (no type punning) and shift, so they
// are correct on big- and little-endian targets alike. p must point at enough octets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace lfe::hal {

constexpr size_t kPrimaryHeaderBytes = 6;
constexpr size_t kCucBytes = 7;                       // secondary header = CUC
constexpr size_t kCucOffset = kPrimaryHeaderBytes;    // 6
constexpr size_t kPayloadOffset = kCucOffset + kCucBytes;  // 13: first application data octet
constexpr size_t kCrcBytes = 2;
constexpr size_t kPacketLengthBias = 7;               // total octets = data length field + 7
constexpr size_t kMaxPacketBytes = 65535u + kPacketLengthBias;

constexpr uint8_t kPacketVersion = 0u;
constexpr uint8_t kSeqFlagsUnsegmented = 0x3u;
constexpr uint16_t kApidMask = 0x07FFu;
constexpr uint16_t kSeqCountMask = 0x3FFFu;

// ---- big-endian put/get ----
inline void putU8(uint8_t* p, uint8_t v) { p[0] = v; }
inline void putU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v & 0xFFu);
}
inline void putU24(uint8_t* p, uint32_t v) {  // low 24 bits of v
  p[0] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[2] = static_cast<uint8_t>(v & 0xFFu);
}
inline void putU32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[3] = static_cast<uint8_t>(v & 0xFFu);
}
// The 64-bit pair is written out octet by octet (no loop): compilers recognise the complete
// pattern and emit one load or store with a byte swap where the processor has one (x86 movbe/
// bswap, ARM rev, PowerPC natively), which they did not for the loop form; the values are the
// same integer operations either way.
inline void putU64(uint8_t* p, uint64_t v) {
  p[0] = static_cast<uint8_t>(v >> 56);
  p[1] = static_cast<uint8_t>((v >> 48) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 40) & 0xFFu);
  p[3] = static_cast<uint8_t>((v >> 32) & 0xFFu);
  p[4] = static_cast<uint8_t>((v >> 24) & 0xFFu);
  p[5] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[6] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[7] = static_cast<uint8_t>(v & 0xFFu);
}
inline void putF64(uint8_t* p, double v) {
  uint64_t bits = 0;
  static_assert(sizeof bits == sizeof v, "binary64 expected");
  std::memcpy(&bits, &v, sizeof bits);
  putU64(p, bits);
}

inline uint8_t getU8(const uint8_t* p) { return p[0]; }
inline uint16_t getU16(const uint8_t* p) {
  return static_cast<uint16_t>((static_cast<uint32_t>(p[0]) << 8) | static_cast<uint32_t>(p[1]));
}
inline uint32_t getU24(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 16) | (static_cast<uint32_t>(p[1]) << 8) |
         static_cast<uint32_t>(p[2]);
}
inline uint32_t getU32(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}
inline uint64_t getU64(const uint8_t* p) {  // see putU64
  return (static_cast<uint64_t>(p[0]) << 56) | (static_cast<uint64_t>(p[1]) << 48) |
         (static_cast<uint64_t>(p[2]) << 40) | (static_cast<uint64_t>(p[3]) << 32) |
         (static_cast<uint64_t>(p[4]) << 24) | (static_cast<uint64_t>(p[5]) << 16) |
         (static_cast<uint64_t>(p[6]) << 8) | static_cast<uint64_t>(p[7]);
}
inline double getF64(const uint8_t* p) {
  const uint64_t bits = getU64(p);
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// ---- primary header ----
struct PrimaryHeader {
  uint8_t version;         // 3 bits
  bool telecommand;        // packet type bit
  bool has_secondary;      // secondary header flag
  uint16_t apid;           // 11 bits
  uint8_t seq_flags;       // 2 bits
  uint16_t seq_count;      // 14 bits
  uint16_t data_length;    // total octets - 7
};

// Writes the 6-octet header of an unsegmented telemetry packet with secondary header:
// version 0, type 0, secondary header flag 1, sequence flags 11. apid and seq_count are masked to
// 11 and 14 bits (the counter wraps modulo 16384). Returns false (nothing written) if
// total_bytes is not in [7, 65542].
bool writeTmPrimaryHeader(uint8_t* buf, uint16_t apid, uint16_t seq_count, size_t total_bytes);

// The same for either packet type (telecommand: type bit 1).
bool writePrimaryHeader(uint8_t* buf, bool telecommand, uint16_t apid, uint16_t seq_count,
                        size_t total_bytes);

// Splits the first 6 octets into fields. False if len < 6. No field is checked.
bool parsePrimaryHeader(const uint8_t* buf, size_t len, PrimaryHeader& out);

// Writes the CUC of t_s at buf (7 octets). False (nothing written) if the time is not encodable
// (codec/cuc.hpp: NaN, negative, >= 2^32 s).
bool putCuc(uint8_t* buf, double t_s);
double getCuc(const uint8_t* buf);  // 7 octets -> seconds since the GPS epoch

// ---- stream framing (host tools) ----
struct PacketInfo {
  uint16_t apid;
  bool telecommand;
  bool has_secondary;
  uint16_t seq_count;
  size_t total_bytes;   // data length field + 7: where the next packet of a stream starts
  bool has_time;        // has_secondary and len >= 13: t_s was read from the CUC
  double t_s;           // [s GPS] CUC time, 0 when !has_time
};

// Reads the primary header and, when the secondary header flag is set and len >= 13, the CUC.
// Returns false if len < 6 or the version is not 0 (not a CCSDS Space Packet: the stream has
// lost its framing). No CRC or length check: total_bytes may exceed len (truncated tail).
bool peekPacket(const uint8_t* buf, size_t len, PacketInfo& info);

}  // namespace lfe::hal
