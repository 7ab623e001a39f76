#include "commanding/uplink.hpp"

#include <cstdio>
#include <stdexcept>

#include "codec/space_packet.hpp"
#include "codec/telecommands.hpp"
#include "table/table.hpp"
#include "uplink/table_service.hpp"

namespace lfe::sim {

std::vector<uint8_t> buildUplinkStream(const std::vector<uint8_t>& image, const UplinkOptions& o,
                                       size_t* n_commands) {
  CoefficientTable t;
  const TableStatus st = decodeTable(image.data(), image.size(), t);
  if (st != TableStatus::Ok) {
    throw std::runtime_error(std::string("table image rejected: ") + tableStatusName(st));
  }
  if (o.max_packet_bytes <= hal::kLoadOverheadBytes || o.max_packet_bytes > hal::kMaxTcBytes) {
    throw std::runtime_error("--max-packet must be in 26.." + std::to_string(hal::kMaxTcBytes));
  }
  if (o.table_id >= 0 && o.table_id != t.table_id) {
    throw std::runtime_error("--table-id " + std::to_string(o.table_id) + " differs from the image's table_id " +
                             std::to_string(t.table_id) + " (the board checks them at VALIDATE)");
  }
  if (!(o.spacing_s > 0.0) || !(o.start_gps_s >= 0.0)) throw std::runtime_error("--start/--spacing out of range");
  const size_t seg = o.max_packet_bytes - hal::kLoadOverheadBytes;
  std::vector<uint8_t> out;
  uint8_t buf[hal::kMaxTcBytes];
  uint16_t seq = o.first_seq;
  size_t n = 0;
  auto release = [&](size_t i) { return o.start_gps_s + static_cast<double>(i) * o.spacing_s; };
  auto emit = [&](TableCommand c) {
    c.seq_count = seq++;
    c.t_s = release(n);
    const size_t len = hal::encodeTableCommand(c, buf, sizeof buf);
    if (len == 0u) throw std::runtime_error("telecommand not encodable (time out of the CUC range?)");
    out.insert(out.end(), buf, buf + len);
    ++n;
  };
  for (size_t off = 0; off < image.size(); off += seg) {
    TableCommand c{};
    c.code = TcCode::Load;
    c.table_id = t.table_id;
    c.image_length = static_cast<uint16_t>(image.size());
    c.offset = static_cast<uint16_t>(off);
    c.length = static_cast<uint16_t>(image.size() - off < seg ? image.size() - off : seg);
    c.data = image.data() + off;
    emit(c);
  }
  TableCommand v{};
  v.code = TcCode::Validate;
  v.table_id = t.table_id;
  emit(v);
  TableCommand a = v;
  a.code = TcCode::Activate;
  a.activation = o.activate_at ? ActivationMode::AtTime : ActivationMode::NextCycle;
  a.activate_at_gps_s = o.activate_at_gps_s;
  if (o.activate_at && !(o.activate_at_gps_s >= release(n))) {
    throw std::runtime_error("--activate-at is before the ACTIVATE's release time " + std::to_string(release(n)));
  }
  emit(a);
  if (o.dump) {
    const double a_at = release(n - 1);
    if (!(o.dump_at_gps_s >= a_at) || (o.activate_at && !(o.dump_at_gps_s > o.activate_at_gps_s))) {
      throw std::runtime_error("--dump-at must be after the ACTIVATE (released at " + std::to_string(a_at) +
                               ") and after the activation time");
    }
    TableCommand d{};
    d.code = TcCode::Dump;
    d.dump_which = DumpWhich::Active;
    d.dump_segment_bytes = static_cast<uint16_t>(seg < TableService::kMinDumpSegmentBytes ? TableService::kMinDumpSegmentBytes : seg);
    d.seq_count = seq++;
    d.t_s = o.dump_at_gps_s;
    const size_t len = hal::encodeTableCommand(d, buf, sizeof buf);
    if (len == 0u) throw std::runtime_error("DUMP telecommand not encodable (time out of the CUC range?)");
    out.insert(out.end(), buf, buf + len);
    ++n;
  }
  if (n_commands) *n_commands = n;
  return out;
}

namespace {

// Calls f(packet, octets, info) for each whole packet of a TM stream in order; stops where the
// stream loses its framing or ends in a truncated packet.
template <typename F>
void forEachPacket(const uint8_t* s, size_t length, F f) {
  size_t at = 0;
  while (at < length) {
    hal::PacketInfo info{};
    if (!hal::peekPacket(s + at, length - at, info) || info.total_bytes > length - at) break;
    f(s + at, info.total_bytes, info);
    at += info.total_bytes;
  }
}

std::string missingRanges(const std::vector<bool>& have) {
  std::string out;
  size_t gaps = 0, missing = 0;
  for (size_t i = 0; i < have.size();) {
    if (have[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < have.size() && !have[j]) ++j;
    if (gaps < 8) out += (gaps ? ", " : "") + std::to_string(i) + ".." + std::to_string(j - 1);
    ++gaps;
    missing += j - i;
    i = j;
  }
  return std::to_string(missing) + " octets missing in " + std::to_string(gaps) + " gap(s): " + out +
         (gaps > 8 ? ", ..." : "");
}

}  // namespace

UplinkTmSummary readUplinkTm(const uint8_t* s, size_t length) {
  UplinkTmSummary sum;
  forEachPacket(s, length, [&](const uint8_t* p, size_t n, const hal::PacketInfo& info) {
    hal::AckTm a{};
    hal::EventTm e{};
    if (info.apid == hal::kApidTableAck && hal::decodeAckTm(p, n, a) == Reject::None) {
      ++sum.acks;
      ++sum.acks_by_reason[ackReasonName(static_cast<AckReason>(a.reason))];
    } else if (info.apid == hal::kApidTableEvent && hal::decodeEventTm(p, n, e) == Reject::None) {
      const std::string name = tableEventName(e.event.id);
      ++sum.events[name];
      char line[160];
      std::snprintf(line, sizeof line, "t=%.1f %s table=%u detail=%u", e.t_s, name.c_str(),
                    static_cast<unsigned>(e.event.table_id), static_cast<unsigned>(e.event.detail));
      sum.event_log.push_back(line);
    }
  });
  return sum;
}

DumpedTable tableFromDumpTm(const uint8_t* s, size_t length, bool inactive, int table_id) {
  const uint8_t which = inactive ? 1u : 0u;
  const char* what = inactive ? "inactive buffer" : "active table";
  DumpedTable out;
  std::map<uint16_t, size_t> tables;  // table id -> segments of this kind
  std::vector<hal::DumpTm> segments;  // of the chosen kind; data points into s
  forEachPacket(s, length, [&](const uint8_t* p, size_t n, const hal::PacketInfo& info) {
    if (info.apid != hal::kApidTableDump) return;
    hal::DumpTm d{};
    if (hal::decodeDumpTm(p, n, d) != Reject::None) {
      ++out.refused_packets;
      return;
    }
    if (d.which != which) return;
    ++tables[d.table_id];
    segments.push_back(d);
  });
  const std::string refused =
      out.refused_packets ? " (" + std::to_string(out.refused_packets) + " dump packet(s) refused by the TM decoder)" : "";
  if (tables.empty()) throw std::runtime_error(std::string("no dump of the ") + what + " in the TM stream" + refused);
  if (table_id < 0 && tables.size() > 1) {
    std::string ids;
    for (const auto& t : tables) ids += (ids.empty() ? "" : ", ") + std::to_string(t.first);
    throw std::runtime_error(std::string("the TM stream dumps several tables (") + what + ": " + ids +
                             "): choose one with --table-id");
  }
  out.table_id = table_id < 0 ? tables.begin()->first : static_cast<uint16_t>(table_id);
  if (!tables.count(out.table_id)) {
    throw std::runtime_error("no dump of table " + std::to_string(out.table_id) + " (" + what + ") in the TM stream");
  }
  const std::string name = "table " + std::to_string(out.table_id) + " (" + what + ")";
  std::vector<bool> have;
  size_t image_length = 0;
  for (const hal::DumpTm& d : segments) {
    if (d.table_id != out.table_id) continue;
    if (out.packets == 0) {
      image_length = d.image_length;
      out.image.assign(image_length, 0u);
      have.assign(image_length, false);
    } else if (d.image_length != image_length) {
      throw std::runtime_error("dump segments of " + name + " disagree in image_length (" + std::to_string(image_length) +
                               " and " + std::to_string(d.image_length) + "): two different images under one id?");
    }
    ++out.packets;
    if (static_cast<size_t>(d.offset) + d.length > image_length) {
      throw std::runtime_error("dump segment of " + name + " at offset " + std::to_string(d.offset) + " (" +
                               std::to_string(d.length) + " octets) runs beyond the image length " +
                               std::to_string(image_length));
    }
    for (size_t i = 0; i < d.length; ++i) {
      const size_t at = d.offset + i;
      if (have[at] && out.image[at] != d.data[i]) {
        throw std::runtime_error("dump segments of " + name + " disagree at octet " + std::to_string(at) +
                                 ": two different images under one id? (dumps at different times)");
      }
      out.image[at] = d.data[i];
      have[at] = true;
    }
  }
  for (bool h : have) {
    if (!h) throw std::runtime_error(name + " incomplete: " + missingRanges(have) + refused);
  }
  uint16_t image_id = 0;
  const TableStatus st = validateTable(out.image.data(), out.image.size(), &image_id);
  if (st != TableStatus::Ok) {
    throw std::runtime_error("the reassembled " + name + " would be rejected on board: " + tableStatusName(st));
  }
  if (image_id != out.table_id) {
    throw std::runtime_error("the reassembled image's own table_id " + std::to_string(image_id) +
                             " differs from the dump's " + std::to_string(out.table_id));
  }
  return out;
}

}  // namespace lfe::sim
