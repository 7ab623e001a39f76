// Framing shared by the encoders and decoders of hal/codec (packets.cpp, telecommands.cpp):
// steps 1-6 of the decoder check order (docs/icd/README.md) and the header/CUC/CRC writers.
// Internal to the codec; users call the encode*/decode* functions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/types.hpp"

namespace lfe::hal {

// Steps 1-6: header, APID in [apid_first, apid_last], packet type (TM or TC), length field + 7 in
// [min_bytes, max_bytes] and equal to len, CRC-16. apid_out: the packet's APID.
Reject checkFrame(const uint8_t* buf, size_t len, bool telecommand, uint16_t apid_first,
                  uint16_t apid_last, size_t min_bytes, size_t max_bytes, uint16_t& apid_out);
// The fixed-size TM form used by the mission's packets.
inline Reject checkFrame(const uint8_t* buf, size_t len, uint16_t apid_first, uint16_t apid_last,
                         size_t fixed_bytes, uint16_t& apid_out) {
  return checkFrame(buf, len, false, apid_first, apid_last, fixed_bytes, fixed_bytes, apid_out);
}

// Header + CUC; false if the packet does not fit or the time is not encodable.
bool beginPacket(uint8_t* buf, size_t cap, size_t total_bytes, uint16_t apid, uint16_t seq_count,
                 double t_s, bool telecommand = false);
// CRC-16 into the last two octets; returns total_bytes.
size_t finishPacket(uint8_t* buf, size_t total_bytes);

}  // namespace lfe::hal
