// Ground side of the table uplink (docs/icd/telecommands.md, docs/design/uplink.md): the timed TC
// stream for one table image, and the reading of the board's table-service TM back.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lfe::sim {

struct UplinkOptions {
  size_t max_packet_bytes = 1024;  // LOAD packets at most this long (26 .. 1024)
  double start_gps_s = 0.0;        // release time of the first TC
  double spacing_s = 1.0;          // between consecutive TCs
  bool activate_at = false;        // ACTIVATE mode 1 at activate_at_gps_s, else mode 0
  double activate_at_gps_s = 0.0;
  bool dump = false;               // a DUMP of the active table after ACTIVATE, released at
  double dump_at_gps_s = 0.0;      //   dump_at_gps_s (segments of max_packet_bytes - 25, >= 64)
  int table_id = -1;               // -1: the image's own table_id
  uint16_t first_seq = 0;
};

// LOAD segments, VALIDATE, ACTIVATE (and DUMP with o.dump) as one TC stream. Throws std::runtime_error when the image is
// not a valid table (the board would refuse it), the options are out of range, or --table-id
// disagrees with the image.
std::vector<uint8_t> buildUplinkStream(const std::vector<uint8_t>& image, const UplinkOptions& o,
                                       size_t* n_commands = nullptr);

// What the board answered, from a TM stream: acknowledgements by reason, events by name.
struct UplinkTmSummary {
  uint64_t acks = 0;
  std::map<std::string, uint64_t> acks_by_reason;
  std::map<std::string, uint64_t> events;
  std::vector<std::string> event_log;  // "t=<s> <event> table=<id> detail=<d>"
};
UplinkTmSummary readUplinkTm(const uint8_t* stream, size_t length);

// One table image reassembled from the board's dump TM (APID 0x134) in a TM stream
// (`lfe-sim replay --tm`; docs/icd/telecommands.md, "Table dump segment TM"), checked as the
// board checks an uplinked image, so that it can be uplinked again as it is (cFE: a dump has the
// load format).
struct DumpedTable {
  std::vector<uint8_t> image;
  uint16_t table_id = 0;
  size_t packets = 0;          // dump segments of this table used (repeated dumps included)
  size_t refused_packets = 0;  // dump-APID packets the TM decoder refused (CRC, length), any table
};
// The dump of the active table (inactive = false) or of the inactive buffer, of table_id (-1: the
// one table the stream dumps). Throws std::runtime_error naming the problem: no dump, several
// tables and none chosen, segments that disagree (image length, octets), octets missing (which),
// an image the board's validator refuses (its status), or whose table_id differs from the dump's.
DumpedTable tableFromDumpTm(const uint8_t* stream, size_t length, bool inactive, int table_id);

}  // namespace lfe::sim
