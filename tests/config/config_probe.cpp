// Compiled by tests/config_check.sh with and without a mission header: the values that reach the
// units through their own headers are the ones the header asked for (EXPECT_* from the command line).
#include "codec/packets.hpp"
#include "codec/telecommands.hpp"
#include "compensator/compensator.hpp"
#include "runner/cycle_runner.hpp"
#include "uplink/table_service.hpp"

static_assert(lfe::hal::kApidStarA == EXPECT_APID_A, "star A APID");
static_assert(lfe::hal::apidOfHead(lfe::Head::C) == EXPECT_APID_C, "star C APID through apidOfHead");
static_assert(lfe::hal::kMaxTcBytes == EXPECT_MAX_TC, "TC bound");
static_assert(lfe::config::kHeadHistory == EXPECT_HISTORY, "head history");
static_assert(lfe::TableService::kMaxEvents == lfe::config::kMaxTableEvents, "events");
int main() { return 0; }
