// COD-006: missionPacketBytes names each mission APID's fixed packet size (the ICD tables) and 0
// for any other APID; host framing trusts length fields only through it.
#include "codec/packets.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

TEST_GROUP(MissionSizes){};

TEST(MissionSizes, FixedSizesFromTheIcd) {
  // Expected totals from docs/icd/*.md byte tables: 51, 67, 61, 169.
  CHECK_EQUAL(51u, lfe::hal::missionPacketBytes(0x101));
  CHECK_EQUAL(51u, lfe::hal::missionPacketBytes(0x102));
  CHECK_EQUAL(51u, lfe::hal::missionPacketBytes(0x103));
  CHECK_EQUAL(67u, lfe::hal::missionPacketBytes(0x110));
  CHECK_EQUAL(61u, lfe::hal::missionPacketBytes(0x120));
  CHECK_EQUAL(169u, lfe::hal::missionPacketBytes(0x121));
  for (unsigned apid : {0x000u, 0x100u, 0x104u, 0x111u, 0x122u, 0x7FFu}) {
    CHECK_EQUAL(0u, lfe::hal::missionPacketBytes(static_cast<uint16_t>(apid)));
  }
}
