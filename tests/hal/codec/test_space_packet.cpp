// CCSDS primary header, big-endian helpers, stream framing (hal/codec/space_packet.hpp).
#include <cstdint>
#include <cstring>

// CppUTest after the standard headers: its leak detector redefines new.
#include <CppUTest/TestHarness.h>

#include "codec/space_packet.hpp"
#include "codec_test_util.hpp"

using namespace lfe::hal;

TEST_GROUP(SpacePacket){};

TEST(SpacePacket, BigEndianPutGet) {
  uint8_t b[8] = {};
  putU16(b, 0x1234u);
  MEMCMP_EQUAL("\x12\x34", b, 2);
  UNSIGNED_LONGS_EQUAL(0x1234u, getU16(b));
  putU24(b, 0xAB123456u);  // only the low 24 bits
  MEMCMP_EQUAL("\x12\x34\x56", b, 3);
  UNSIGNED_LONGS_EQUAL(0x123456u, getU24(b));
  putU32(b, 0xDEADBEEFu);
  MEMCMP_EQUAL("\xDE\xAD\xBE\xEF", b, 4);
  UNSIGNED_LONGS_EQUAL(0xDEADBEEFu, getU32(b));
  putF64(b, 1.0);  // IEEE-754 0x3FF0000000000000
  MEMCMP_EQUAL("\x3F\xF0\x00\x00\x00\x00\x00\x00", b, 8);
  putF64(b, -2.5);  // 0xC004000000000000
  MEMCMP_EQUAL("\xC0\x04\x00\x00\x00\x00\x00\x00", b, 8);
  CHECK_EQUAL(-2.5, getF64(b));
  putF64(b, 0.1);  // 0x3FB999999999999A
  MEMCMP_EQUAL("\x3F\xB9\x99\x99\x99\x99\x99\x9A", b, 8);
  CHECK_TRUE(codec_test::sameBits(0.1, getF64(b)));
  putF64(b, -0.0);
  MEMCMP_EQUAL("\x80\x00\x00\x00\x00\x00\x00\x00", b, 8);
  CHECK_TRUE(codec_test::sameBits(-0.0, getF64(b)));
}

// Hand-written expectation: APID 0x101, seq count 4242 (0x1092), 51-octet packet.
//   octet 0 = 000 0 1 001 = 0x09 (version 0, TM, secondary header, APID bits 10-8 = 001)
//   octet 1 = 0x01 (APID bits 7-0), octets 2-3 = 11 01 0000 1001 0010 = 0xD0 0x92,
//   octets 4-5 = 51 - 7 = 44 = 0x00 0x2C.
TEST(SpacePacket, PrimaryHeaderBytesByHand) {
  uint8_t b[6] = {};
  CHECK_TRUE(writeTmPrimaryHeader(b, 0x101u, 4242u, 51u));
  MEMCMP_EQUAL("\x09\x01\xD0\x92\x00\x2C", b, 6);
  // Counter wraps modulo 2^14, APID masked to 11 bits.
  CHECK_TRUE(writeTmPrimaryHeader(b, 0x7FFu, 0x4000u + 5u, 7u));
  MEMCMP_EQUAL("\x0F\xFF\xC0\x05\x00\x00", b, 6);
  CHECK_FALSE(writeTmPrimaryHeader(b, 0x101u, 0u, 6u));
  CHECK_FALSE(writeTmPrimaryHeader(b, 0x101u, 0u, 65543u));
  CHECK_TRUE(writeTmPrimaryHeader(b, 0x101u, 0u, 65542u));
  MEMCMP_EQUAL("\x09\x01\xC0\x00\xFF\xFF", b, 6);
}

TEST(SpacePacket, ParsePrimaryHeader) {
  const uint8_t tc[6] = {0x18, 0x42, 0x40, 0x07, 0x01, 0x00};  // 000 1 1 000 0100 0010, flags 01
  PrimaryHeader h{};
  CHECK_FALSE(parsePrimaryHeader(tc, 5, h));
  CHECK_TRUE(parsePrimaryHeader(tc, 6, h));
  UNSIGNED_LONGS_EQUAL(0u, h.version);
  CHECK_TRUE(h.telecommand);
  CHECK_TRUE(h.has_secondary);
  UNSIGNED_LONGS_EQUAL(0x042u, h.apid);
  UNSIGNED_LONGS_EQUAL(1u, h.seq_flags);
  UNSIGNED_LONGS_EQUAL(7u, h.seq_count);
  UNSIGNED_LONGS_EQUAL(256u, h.data_length);
}

TEST(SpacePacket, CucField) {
  uint8_t b[7] = {};
  CHECK_TRUE(putCuc(b, 1400000000.25));
  MEMCMP_EQUAL("\x53\x72\x4E\x00\x40\x00\x00", b, 7);
  CHECK_EQUAL(1400000000.25, getCuc(b));
  CHECK_FALSE(putCuc(b, -1.0));
}

TEST(SpacePacket, PeekFramesAStream) {
  uint8_t stream[51 + 67 + 61 + 169] = {};
  size_t n = 0;
  n += codec_test::encStar(stream + n, sizeof stream - n);
  n += codec_test::encGps(stream + n, sizeof stream - n);
  n += codec_test::encAtt(stream + n, sizeof stream - n);
  n += codec_test::encDiag(stream + n, sizeof stream - n);
  UNSIGNED_LONGS_EQUAL(sizeof stream, n);
  const uint16_t apids[4] = {0x101, 0x110, 0x120, 0x121};
  const uint16_t seqs[4] = {4242, 321, 9876, 9876};
  const double times[4] = {1400000000.25, 1400000001.0, 1400000000.5, 1400000000.5};
  const size_t sizes[4] = {51, 67, 61, 169};
  size_t at = 0;
  for (int i = 0; i < 4; ++i) {
    PacketInfo info{};
    CHECK_TRUE(peekPacket(stream + at, n - at, info));
    UNSIGNED_LONGS_EQUAL(apids[i], info.apid);
    CHECK_FALSE(info.telecommand);
    CHECK_TRUE(info.has_secondary);
    UNSIGNED_LONGS_EQUAL(seqs[i], info.seq_count);
    UNSIGNED_LONGS_EQUAL(sizes[i], info.total_bytes);
    CHECK_TRUE(info.has_time);
    CHECK_EQUAL(times[i], info.t_s);
    at += info.total_bytes;
  }
  UNSIGNED_LONGS_EQUAL(n, at);
}

TEST(SpacePacket, PeekShortAndForeignBuffers) {
  uint8_t b[51] = {};
  codec_test::encStar(b, sizeof b);
  PacketInfo info{};
  CHECK_FALSE(peekPacket(b, 5, info));
  CHECK_FALSE(peekPacket(nullptr, 51, info));
  CHECK_TRUE(peekPacket(b, 6, info));  // header only: size known, no time
  UNSIGNED_LONGS_EQUAL(51u, info.total_bytes);
  CHECK_FALSE(info.has_time);
  CHECK_EQUAL(0.0, info.t_s);
  CHECK_TRUE(peekPacket(b, 12, info));
  CHECK_FALSE(info.has_time);
  CHECK_TRUE(peekPacket(b, 13, info));
  CHECK_TRUE(info.has_time);
  b[0] |= 0x20u;  // version 1: not a Space Packet, framing lost
  CHECK_FALSE(peekPacket(b, sizeof b, info));
  b[0] = 0x01;  // version 0, no secondary header
  CHECK_TRUE(peekPacket(b, sizeof b, info));
  CHECK_FALSE(info.has_secondary);
  CHECK_FALSE(info.has_time);
}
