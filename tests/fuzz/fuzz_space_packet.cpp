// Fuzz target: CCSDS primary header parsing, writing and stream peeking
// (hal/codec/space_packet.hpp). Properties:
//  S1 parsePrimaryHeader succeeds iff len >= 6, and its fields are the header's bit fields
//     (re-assembled here independently) within their widths;
//  S2 a header of this mission's TM form (version 0, TM, secondary header, unsegmented) is
//     reproduced octet for octet by writeTmPrimaryHeader(apid, seq, data length + 7);
//  S3 writeTmPrimaryHeader refuses totals outside [7, 65542] and then writes nothing;
//  S4 peekPacket succeeds iff the header parses with version 0; it agrees with the parsed fields,
//     total_bytes = data length + 7, and reads the CUC exactly when the secondary header flag is
//     set and 13 octets are there;
//  S5 missionPacketBytes names one of the four fixed sizes or 0.
#include "codec/packets.hpp"
#include "codec/space_packet.hpp"
#include "fuzz_support.hpp"

using namespace lfe::hal;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  PrimaryHeader h{};
  const bool parsed = parsePrimaryHeader(data, size, h);
  FUZZ_CHECK(parsed == (size >= kPrimaryHeaderBytes));  // S1
  PacketInfo info{};
  const bool peeked = peekPacket(data, size, info);
  if (!parsed) {
    FUZZ_CHECK(!peeked);
    return 0;
  }
  FUZZ_CHECK(h.version < 8u && h.apid <= 0x7FFu && h.seq_flags < 4u && h.seq_count <= 0x3FFFu);
  const unsigned word0 = (static_cast<unsigned>(data[0]) << 8) | data[1];
  const unsigned word1 = (static_cast<unsigned>(data[2]) << 8) | data[3];
  FUZZ_CHECK(((static_cast<unsigned>(h.version) << 13) | (h.telecommand ? 1u << 12 : 0u) |
              (h.has_secondary ? 1u << 11 : 0u) | h.apid) == word0);
  FUZZ_CHECK(((static_cast<unsigned>(h.seq_flags) << 14) | h.seq_count) == word1);
  FUZZ_CHECK(h.data_length == ((static_cast<unsigned>(data[4]) << 8) | data[5]));

  const size_t total = static_cast<size_t>(h.data_length) + kPacketLengthBias;
  if (h.version == 0u && !h.telecommand && h.has_secondary && h.seq_flags == 3u) {  // S2
    uint8_t out[kPrimaryHeaderBytes] = {};
    FUZZ_CHECK(writeTmPrimaryHeader(out, h.apid, h.seq_count, total));
    FUZZ_CHECK(std::memcmp(out, data, kPrimaryHeaderBytes) == 0);
  }
  uint8_t untouched[kPrimaryHeaderBytes];  // S3
  std::memset(untouched, lfe::fuzz::kSentinel, sizeof untouched);
  FUZZ_CHECK(!writeTmPrimaryHeader(untouched, h.apid, h.seq_count, total % kPacketLengthBias));
  FUZZ_CHECK(!writeTmPrimaryHeader(untouched, h.apid, h.seq_count, kMaxPacketBytes + 1u + total));
  for (uint8_t b : untouched) FUZZ_CHECK(b == lfe::fuzz::kSentinel);

  FUZZ_CHECK(peeked == (h.version == 0u));  // S4
  if (peeked) {
    FUZZ_CHECK(info.apid == h.apid && info.telecommand == h.telecommand &&
               info.has_secondary == h.has_secondary && info.seq_count == h.seq_count);
    FUZZ_CHECK(info.total_bytes == total);
    FUZZ_CHECK(info.has_time == (h.has_secondary && size >= kPayloadOffset));
    if (info.has_time) {
      FUZZ_CHECK(lfe::fuzz::sameBits(info.t_s, getCuc(data + kCucOffset)));
    } else {
      FUZZ_CHECK(lfe::fuzz::sameBits(info.t_s, 0.0));
    }
  }
  const size_t fixed = missionPacketBytes(h.apid);  // S5
  FUZZ_CHECK(fixed == 0u || fixed == kStarSampleBytes || fixed == kGpsFixBytes ||
             fixed == kAttitudeTmBytes || fixed == kDiagnosticsTmBytes);
  return 0;
}
