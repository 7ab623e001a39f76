# lfe_fsw: the on-board compensator core. Heap-free, exception-free, deterministic.
# One folder per unit; each unit's .cpp files are part of the one static library.
set(LFE_FSW_UNITS common math attitude model phase table compensator uplink)
set(LFE_FSW_SOURCES "")
foreach(unit IN LISTS LFE_FSW_UNITS)
  file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${unit}/*.cpp)
  list(APPEND LFE_FSW_SOURCES ${unit_sources})
endforeach()
lfe_static_library(lfe_fsw ${LFE_FSW_SOURCES})
target_include_directories(lfe_fsw ${LFE_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfe_fsw ${LFE_SCOPE} lfe_eigen_config)
if(LFE_SCOPE STREQUAL "PUBLIC")
  target_link_libraries(lfe_fsw PRIVATE lfe_flight_options)
endif()

# A mission's own configuration header (fsw/common/config.hpp): its #include path, e.g.
# -DLFE_MISSION_CONFIG=my_mission_cfg.hpp with its folder in LFE_MISSION_CONFIG_DIR. Carried to
# every user of lfe_fsw, so that the libraries and their users see the same values.
set(LFE_MISSION_CONFIG "" CACHE STRING "mission header overriding the LFE_CFG_* values of fsw/common/config.hpp")
set(LFE_MISSION_CONFIG_DIR "" CACHE PATH "folder of LFE_MISSION_CONFIG")
if(LFE_MISSION_CONFIG)
  target_compile_definitions(lfe_fsw ${LFE_SCOPE} "LFE_MISSION_CONFIG=\"${LFE_MISSION_CONFIG}\"")
  if(LFE_MISSION_CONFIG_DIR)
    target_include_directories(lfe_fsw ${LFE_SCOPE} ${LFE_MISSION_CONFIG_DIR})
  endif()
endif()
