# Host tools. Host rules: exceptions, heap and the standard library are fine here.
# lfe_sim_core: the host-side library the tools and the tests share.
file(GLOB LFE_SIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
lfe_static_library(lfe_sim_core ${LFE_SIM_CORE_SOURCES})
target_include_directories(lfe_sim_core ${LFE_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfe_sim_core ${LFE_SCOPE} lfe_hal_host lfe_hal lfe_fsw)
if(LFE_SCOPE STREQUAL "PUBLIC")
  target_compile_options(lfe_sim_core PRIVATE -Wall -Wextra -Werror)
endif()

# lfe_sim_ground: the ground chain and the realistic simulator (ERFA, plotting, files by the
# gigabyte): host only. On a flight target (LFE_PLATFORM set) lfe-sim keeps replay, simple and
# compare, the V&V engineer's part, and lfe-ground is not built.
set(LFE_WITH_GROUND OFF)
if(NOT LFE_PLATFORM)
  set(LFE_WITH_GROUND ON)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
  file(GLOB LFE_SIM_GROUND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ground/*.cpp)
  add_library(lfe_sim_ground STATIC ${LFE_SIM_GROUND_SOURCES})
  target_include_directories(lfe_sim_ground PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfe_sim_ground PUBLIC lfe_sim_core PkgConfig::ERFA)
  target_compile_options(lfe_sim_ground PRIVATE -Wall -Wextra -Werror)
  # The plotting script the ground tools call (sim/ground/plot.cpp; $LFE_PLOT_SCRIPT overrides).
  target_compile_definitions(lfe_sim_ground PRIVATE
    LFE_PLOT_SCRIPT_DEFAULT="${PROJECT_SOURCE_DIR}/sim/scripts/lfe_plot.py")
endif()

add_executable(lfe-sim lfe_sim/main.cpp ${LFE_TARGET_STARTUP})
target_link_libraries(lfe-sim PRIVATE lfe_sim_core)
target_compile_options(lfe-sim PRIVATE -Wall -Wextra -Werror)
if(LFE_WITH_GROUND)
  target_link_libraries(lfe-sim PRIVATE lfe_sim_ground)
  target_compile_definitions(lfe-sim PRIVATE LFE_WITH_GROUND=1)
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

if(LFE_WITH_GROUND)
  add_executable(lfe-ground lfe_ground/main.cpp)
  target_link_libraries(lfe-ground PRIVATE lfe_sim_ground)
  target_compile_options(lfe-ground PRIVATE -Wall -Wextra -Werror)
endif()

# lfe-perf: the cycle between two markers, for exact instruction counts under qemu (make
# target-perf, docs/design/performance.md); reference_cycle.cpp is the straightforward baseline.
add_executable(lfe-perf bench/lfe_perf.cpp bench/reference_cycle.cpp ${LFE_TARGET_STARTUP})
target_link_libraries(lfe-perf PRIVATE lfe_sim_core)
target_compile_options(lfe-perf PRIVATE -Wall -Wextra -Werror)
