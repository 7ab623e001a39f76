# Platform settings for the Cortex-M7 target (flags only; compilers: toolchain/cortex-m7.cmake).
#   -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard   the M7 with its double-precision FPU
#   rdimon.specs          newlib with semihosting: stdio and the command line reach the host
#   mps2-an500.ld         the board's memory map; startup.cpp enables the FPU before newlib's
#                         start (newlib's own does not), from the vector table at address 0
# -ffp-contract=off comes from cmake/FlightOptions.cmake: GCC fuses multiply-adds on ARMv7E-M by
# default, which would change the results' last bits.
#
# The package (cmake/Package.cmake) passes these on: the ABI options with lfe::fsw (every object
# linked with the libraries needs them), the board's start, linker script and link options with
# lfe::platform (for executables that run on this emulated board; a real board brings its own).
set(LFE_PLATFORM_ABI_OPTIONS -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb)
set(LFE_PLATFORM_LINK_OPTIONS --specs=rdimon.specs -Wl,--gc-sections)
set(LFE_PLATFORM_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/../m7/mps2-an500.ld)
set(LFE_TARGET_STARTUP ${CMAKE_CURRENT_LIST_DIR}/../m7/startup.cpp)
add_compile_options(${LFE_PLATFORM_ABI_OPTIONS})
add_link_options(${LFE_PLATFORM_ABI_OPTIONS} ${LFE_PLATFORM_LINK_OPTIONS} -T${LFE_PLATFORM_LINKER_SCRIPT})

# Header-only host libraries of the replay tool (CLI11, nlohmann-json) live in /usr/include, which
# the bare-metal compiler must not search (glibc's headers are there too): link just those two.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/header-only)
foreach(dir CLI nlohmann)
  if(NOT EXISTS ${PROJECT_BINARY_DIR}/header-only/${dir})
    file(CREATE_LINK /usr/include/${dir} ${PROJECT_BINARY_DIR}/header-only/${dir} SYMBOLIC)
  endif()
endforeach()
include_directories(SYSTEM ${PROJECT_BINARY_DIR}/header-only)

# Tests on the target: CTest runs each runner through qemu (tests/targets/qemu-m7.sh).
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_LIST_DIR}/../../tests/targets/qemu-m7.sh)
# The trig accuracy tests take their references from a long double wider than double; newlib's
# long double on ARM is double, so they are left out here (as are the model's and the phase's
# accuracy tests, by their own #if). The host runs them, and the golden replay checks these
# kernels bit for bit on this target.
set(LFE_TARGET_TEST_EXCLUDE fsw/math/test_trig.cpp)
