// A mission configuration header (fsw/common/config.hpp, docs/design/configuration.md): another
// mission's APIDs, a longer head history and a smaller telecommand bound. lfe is built with it
// (-DLFE_MISSION_CONFIG=integrator_mission_cfg.hpp -DLFE_MISSION_CONFIG_DIR=<this folder>), and
// lfe::fsw / lfe.pc hand it on, so the example, which takes every APID from the hal headers, talks
// the mission's APIDs without a change. The three star-tracker APIDs are consecutive (A, B, C):
// the star-sample decoder maps an APID to its head by its offset from A.
#pragma once
#define LFE_CFG_APID_STAR_A 0x201
#define LFE_CFG_APID_STAR_B 0x202
#define LFE_CFG_APID_STAR_C 0x203
#define LFE_CFG_APID_GPS 0x210
#define LFE_CFG_APID_ATTITUDE_TM 0x220
#define LFE_CFG_APID_DIAGNOSTICS_TM 0x221
#define LFE_CFG_APID_TABLE_TC 0x230
#define LFE_CFG_APID_TABLE_ACK 0x231
#define LFE_CFG_APID_TABLE_EVENT 0x232
#define LFE_CFG_APID_TABLE_STATUS 0x233
#define LFE_CFG_APID_TABLE_DUMP 0x234
#define LFE_CFG_HEAD_HISTORY 16
#define LFE_CFG_MAX_TC_BYTES 512
