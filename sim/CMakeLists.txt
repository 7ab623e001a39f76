# The simulator (docs/architecture.md, "Folders"): the world and the spacecraft, and verification
# against the simulator's truth. Host rules: exceptions, heap and the standard library are fine
# here. Builds on ground/ (the files, the replay, the camera), never the other way round.
#
# lfe_sim_core: the part that also builds for the flight targets (lfe-sim replay, simple and
# compare run there under qemu): the simple scenario, the truth's datum conversions, compare.
file(GLOB LFE_SIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
lfe_static_library(lfe_sim_core ${LFE_SIM_CORE_SOURCES})
target_include_directories(lfe_sim_core ${LFE_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfe_sim_core ${LFE_SCOPE} lfe_ground_core)
if(LFE_SCOPE STREQUAL "PUBLIC")
  target_compile_options(lfe_sim_core PRIVATE -Wall -Wextra -Werror)
endif()

# lfe_sim_host: the realistic simulator (world/: scenario, orbit, deformation, generate, the
# calibration field) and the evaluations against truth (verify/): host only. On a flight target
# (LFE_PLATFORM set) lfe-sim keeps replay, simple and compare, the V&V engineer's part.
set(LFE_SIM_HOST OFF)
if(NOT LFE_PLATFORM)
  set(LFE_SIM_HOST ON)
  file(GLOB LFE_SIM_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/world/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/verify/*.cpp)
  add_library(lfe_sim_host STATIC ${LFE_SIM_HOST_SOURCES})
  target_include_directories(lfe_sim_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfe_sim_host PUBLIC lfe_sim_core lfe_ground_host)
  target_compile_options(lfe_sim_host PRIVATE -Wall -Wextra -Werror)
endif()

add_executable(lfe-sim lfe_sim/main.cpp ${LFE_TARGET_STARTUP})
target_link_libraries(lfe-sim PRIVATE lfe_sim_core)
target_compile_options(lfe-sim PRIVATE -Wall -Wextra -Werror)
if(LFE_SIM_HOST)
  target_link_libraries(lfe-sim PRIVATE lfe_sim_host)
  target_compile_definitions(lfe-sim PRIVATE LFE_SIM_HOST=1)
endif()

add_executable(lfe-bench bench/lfe_bench.cpp ${LFE_TARGET_STARTUP})
target_link_libraries(lfe-bench PRIVATE lfe_sim_core)
target_compile_options(lfe-bench PRIVATE -Wall -Wextra -Werror)

# lfe-faults: the fault campaign (docs/design/faults.md; host only: it forks a process per case).
if(NOT LFE_PLATFORM)
  add_library(lfe_sim_faults STATIC faults/score.cpp faults/cases.cpp)
  target_include_directories(lfe_sim_faults PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfe_sim_faults PUBLIC lfe_sim_core)
  target_compile_options(lfe_sim_faults PRIVATE -Wall -Wextra -Werror)
  add_executable(lfe-faults faults/main.cpp)
  target_link_libraries(lfe-faults PRIVATE lfe_sim_faults)
  target_compile_options(lfe-faults PRIVATE -Wall -Wextra -Werror)
endif()

# lfe-perf: the cycle between two markers, for exact instruction counts under qemu (make
# target-perf, docs/design/performance.md); reference_cycle.cpp is the straightforward baseline.
add_executable(lfe-perf bench/lfe_perf.cpp bench/reference_cycle.cpp ${LFE_TARGET_STARTUP})
target_link_libraries(lfe-perf PRIVATE lfe_sim_core)
target_compile_options(lfe-perf PRIVATE -Wall -Wextra -Werror)
