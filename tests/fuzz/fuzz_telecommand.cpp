// Fuzz target: the table-service telecommand decoder (hal/codec/telecommands.hpp,
// docs/icd/telecommands.md) and the board's TC handler behind it (fsw/uplink TableService,
// docs/design/uplink.md). The input is a TC stream: packets framed by their primary header (the
// first unframeable rest is one last packet), at most kMaxCommands of them, fed in order to one
// TableService and Compensator, with a cycle boundary after each, at epochs 0.1 s apart.
//
// Decoder, per packet:
//  D1 the reason is inside lfe::Reject, and the output is untouched unless the packet is accepted;
//  D2 an accepted packet is at most kMaxTcBytes long and is a TC of APID 0x130;
//  D3 an accepted known command re-encodes to the same length and, whenever its CUC times are the
//     ones the decoded times encode to, to the same octets (otherwise they differ only in the
//     CUC fields and the CRC); an encoder refusal is only allowed for a time at 2^32 s.
// Handler, per accepted command (UPL-001..008):
//  H1 the acknowledgement reason is inside AckReason; accepted + rejected counts every TC;
//  H2 handle() never changes the active table (only cycleBoundary does), and a refused LOAD
//     writes no octet of the inactive buffer;
//  H3 status invariants: octets loaded <= image length <= kMaxTableImageSize, a defined buffer
//     state, Complete/Validated only with every octet loaded;
//  H4 a table becomes active only at a cycle boundary, only as the octets of an image whose
//     VALIDATE was accepted (unchanged since), which the board's validator accepts, and the
//     active table re-encodes to those octets bit for bit (the dump, TBL-001);
//  H5 at most TableService::kMaxEvents events are queued per call.
// Each input runs twice: as given, and with every framed packet's CRC-16 recomputed, so that the
// checks behind the CRC and the handler are reached by mutations that did not solve the CRC.
#include <vector>

#include "codec/crc16.hpp"
#include "codec/space_packet.hpp"
#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "fuzz_support.hpp"
#include "table/table.hpp"
#include "uplink/table_service.hpp"

namespace {

using namespace lfe;

constexpr size_t kMaxCommands = 64;
constexpr double kStartGpsS = 1400000000.0;

struct Board {
  Compensator comp;
  TableService svc;
  std::vector<uint8_t> validated;  // the inactive image as its last accepted VALIDATE saw it
  uint32_t handled = 0;
};

std::vector<uint8_t> activeImage(const Compensator& comp) {
  std::vector<uint8_t> img(kMaxTableImageSize);
  img.resize(encodeTable(comp.table(), img.data(), img.size()));
  return img;
}

bool sameExceptTimes(const uint8_t* a, const uint8_t* b, size_t n, bool activate) {
  for (size_t i = 0; i < n; ++i) {
    const bool cuc = (i >= 6 && i < 13) || (activate && i >= hal::tc_offset::kActTime && i < hal::tc_offset::kActTime + 7);
    const bool crc = i + 2 >= n;
    if (!cuc && !crc && a[i] != b[i]) return false;
  }
  return true;
}

void checkReencode(const uint8_t* p, size_t n, const TableCommand& c) {  // D3
  if (static_cast<uint8_t>(c.code) < 1u || static_cast<uint8_t>(c.code) > 6u) return;  // unknown code
  std::vector<uint8_t> out(hal::kMaxTcBytes + 8u);
  const size_t m = hal::encodeTableCommand(c, out.data(), out.size());
  if (m == 0u) {
    FUZZ_CHECK(c.t_s >= 4294967296.0 || (c.code == TcCode::Activate && c.activate_at_gps_s >= 4294967296.0));
    return;
  }
  FUZZ_CHECK(m == n);
  if (std::memcmp(out.data(), p, n) != 0) FUZZ_CHECK(sameExceptTimes(out.data(), p, n, c.code == TcCode::Activate));
}

void checkStatus(const Board& b) {  // H3
  const TableServiceStatus s = b.svc.status(b.comp);
  FUZZ_CHECK(s.inactive_bytes_loaded <= s.inactive_image_length || s.buffer_state == BufferState::Empty);
  FUZZ_CHECK(s.inactive_image_length <= kMaxTableImageSize);
  FUZZ_CHECK(static_cast<uint8_t>(s.buffer_state) <= static_cast<uint8_t>(BufferState::Failed));
  if (s.buffer_state == BufferState::Complete || s.buffer_state == BufferState::Validated) {
    FUZZ_CHECK(s.inactive_bytes_loaded == s.inactive_image_length);
  }
  FUZZ_CHECK(static_cast<uint16_t>(s.tc_accepted + s.tc_rejected) == static_cast<uint16_t>(b.handled));  // H1
}

void handleOne(Board& b, const TableCommand& c, double t_now) {
  const bool had = b.comp.hasTable();
  const std::vector<uint8_t> before_table = had ? activeImage(b.comp) : std::vector<uint8_t>();
  const std::vector<uint8_t> before_buf(b.svc.image(), b.svc.image() + kMaxValidTableImageSize);
  uint8_t detail = 0;
  const AckReason r = b.svc.handle(c, t_now, b.comp, detail);
  ++b.handled;
  FUZZ_CHECK(static_cast<uint8_t>(r) < static_cast<uint8_t>(AckReason::kCount));  // H1
  FUZZ_CHECK(b.comp.hasTable() == had);                                            // H2
  if (had) FUZZ_CHECK(activeImage(b.comp) == before_table);
  if (c.code == TcCode::Load && r != AckReason::Accepted) {
    FUZZ_CHECK(std::memcmp(before_buf.data(), b.svc.image(), kMaxValidTableImageSize) == 0);
  }
  if (c.code == TcCode::Validate && r == AckReason::Accepted) {
    b.validated.assign(b.svc.image(), b.svc.image() + b.svc.imageLength());
  }
}

void boundary(Board& b, double t_now) {  // H4, H5
  const bool was = b.comp.hasTable();
  const std::vector<uint8_t> before = was ? activeImage(b.comp) : std::vector<uint8_t>();
  if (b.svc.cycleBoundary(t_now, b.comp)) {
    const std::vector<uint8_t> img(b.svc.image(), b.svc.image() + b.svc.imageLength());
    FUZZ_CHECK(b.comp.hasTable());
    FUZZ_CHECK(img == b.validated);
    FUZZ_CHECK(validateTable(img.data(), img.size(), nullptr) == TableStatus::Ok);
    FUZZ_CHECK(activeImage(b.comp) == img);
  } else {
    FUZZ_CHECK(b.comp.hasTable() == was);
    if (was) FUZZ_CHECK(activeImage(b.comp) == before);
  }
  TableEvent ev[TableService::kMaxEvents + 1];
  FUZZ_CHECK(b.svc.takeEvents(ev, TableService::kMaxEvents + 1) <= TableService::kMaxEvents);
}

void runStream(const uint8_t* data, size_t size) {
  Board b;
  size_t at = 0;
  double t_now = kStartGpsS;
  for (size_t k = 0; k < kMaxCommands && at < size; ++k) {
    hal::PacketInfo info{};
    size_t n = size - at;
    if (hal::peekPacket(data + at, n, info) && info.total_bytes <= n) n = info.total_bytes;
    const uint8_t* p = data + at;
    at += n;
    TableCommand c;
    fuzz::fillSentinel(c);
    const Reject rej = hal::decodeTableCommand(p, n, c);
    FUZZ_CHECK(fuzz::rejectInEnum(rej));  // D1
    if (rej != Reject::None) {
      FUZZ_CHECK(fuzz::isSentinel(c));
      b.svc.countInvalidPacket();
      ++b.handled;
    } else {
      FUZZ_CHECK(n <= hal::kMaxTcBytes && (p[0] & 0x10u) != 0u);  // D2: type 1 (TC)
      FUZZ_CHECK((((p[0] & 0x07u) << 8) | p[1]) == hal::kApidTableTc);
      checkReencode(p, n, c);
      handleOne(b, c, t_now);
    }
    checkStatus(b);
    boundary(b, t_now);
    t_now += 0.1;
  }
}

// The same stream with every framed packet's CRC-16 recomputed over the rest of the packet.
std::vector<uint8_t> resealed(const uint8_t* data, size_t size) {
  std::vector<uint8_t> s(data, data + size);
  size_t at = 0;
  while (at < s.size()) {
    hal::PacketInfo info{};
    if (!hal::peekPacket(s.data() + at, s.size() - at, info) || info.total_bytes > s.size() - at ||
        info.total_bytes < 8u) {
      break;
    }
    uint8_t* p = s.data() + at;
    hal::putU16(p + info.total_bytes - 2u, hal::crc16Ccitt(p, info.total_bytes - 2u));
    at += info.total_bytes;
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  runStream(data, size);
  const std::vector<uint8_t> s = resealed(data, size);
  runStream(s.data(), s.size());
  return 0;
}
