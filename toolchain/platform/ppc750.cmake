# Platform settings for the PowerPC 750 target (flags only; compilers: toolchain/ppc750-linux.cmake).
#   -mcpu=750          the RAD750's core (hardware double FPU)
#   -static            one self-contained binary for qemu-ppc, no target sysroot needed at run time
# -ffp-contract=off comes from cmake/FlightOptions.cmake: GCC fuses multiply-adds on PowerPC by
# default, which would change the results' last bits.
#
# The package (cmake/Package.cmake) passes the ABI option on with lfe::fsw, -static with
# lfe::platform (executables for qemu-ppc).
set(LFE_PLATFORM_ABI_OPTIONS -mcpu=750)
set(LFE_PLATFORM_LINK_OPTIONS -static)
add_compile_options(${LFE_PLATFORM_ABI_OPTIONS})
add_link_options(${LFE_PLATFORM_LINK_OPTIONS})

# Tests on the target run through qemu-ppc (the toolchain file's CMAKE_CROSSCOMPILING_EMULATOR).
# Their libm references: tests/targets/ppc_libm_shim.cpp says why glibc's double functions are
# replaced there for this target.
set(LFE_TARGET_TEST_SUPPORT ${CMAKE_CURRENT_LIST_DIR}/../../tests/targets/ppc_libm_shim.cpp)
