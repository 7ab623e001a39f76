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
