# An integrator's project around the lfe on-board libraries (docs/integrator-guide.md): its own
# ports over an in-memory transport, a compensator, a coefficient table by telecommand and from the
# non-volatile store, cycles through hal's CycleRunner. It adds no compile flag: the flight settings
# come with lfe::fsw and lfe::hal.
#
#   against an installed lfe (cmake --install <lfe build> --prefix P):
#     cmake -S examples/integrator -B build/integrator -DCMAKE_PREFIX_PATH=P
#   for the Cortex-M7, against a prefix installed from a cortex-m7 build:
#     cmake -S examples/integrator -B build/integrator-m7 -DCMAKE_PREFIX_PATH=P-m7 \
#           -DCMAKE_TOOLCHAIN_FILE=<lfe>/toolchain/cortex-m7.cmake
#   with lfe's sources as a part of this build (add_subdirectory):
#     cmake -S examples/integrator -B build/integrator -DLFE_SOURCE_TREE=<lfe source tree>
cmake_minimum_required(VERSION 3.22)
project(lfe_integrator_example VERSION 0.2.0 LANGUAGES CXX)

set(LFE_SOURCE_TREE "" CACHE PATH "lfe's source tree, built as a part of this project instead of find_package(lfe)")
if(LFE_SOURCE_TREE)
  add_subdirectory(${LFE_SOURCE_TREE} lfe)
else()
  find_package(lfe 0.2 REQUIRED)
endif()

add_executable(integrator src/main.cpp src/board_ports.cpp src/spacecraft.cpp src/ground_station.cpp)
target_link_libraries(integrator PRIVATE lfe::hal lfe::fsw)
# A cross build: the board the package was built for (start code, linker script, link options).
if(TARGET lfe::platform)
  target_link_libraries(integrator PRIVATE lfe::platform)
endif()
