// An example mission configuration (fsw/common/config.hpp): other APIDs for the star trackers,
// (consecutive, as the decoder requires), a longer head history and a smaller TC bound. Used by tests/config_check.sh.
#pragma once
#define LFE_CFG_APID_STAR_A 0x201
#define LFE_CFG_APID_STAR_B 0x202
#define LFE_CFG_APID_STAR_C 0x203
#define LFE_CFG_HEAD_HISTORY 16
#define LFE_CFG_MAX_TC_BYTES 512
