# Fuzz targets (docs/design/verification.md). One name per target: fuzz_<name>.cpp holds its
# LLVMFuzzerTestOneInput and properties, tests/fuzz/<name>/ its seed corpus (written by
# make_seeds.cpp). Adding a target: fuzz_<name>.cpp, the name in this list, and its seeds in
# make_seeds.cpp.
set(LFE_FUZZ_TARGETS
  star_sample gps_fix attitude_tm diagnostics_tm space_packet cuc table recorded_stream telecommand)

set(LFE_FUZZ_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(lfe_fuzz_executable target name)
  target_include_directories(${target} PRIVATE ${LFE_FUZZ_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE lfe_hal_host lfe_hal lfe_fsw)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

if(LFE_BUILD_FUZZ)
  # preset fuzz (clang): instrumented libraries (CMAKE_CXX_FLAGS: fuzzer-no-link, address,
  # undefined), each target linked with libFuzzer's main. tests/fuzz/run.sh runs them.
  add_custom_target(lfe_fuzz_all)
  foreach(name IN LISTS LFE_FUZZ_TARGETS)
    add_executable(fuzz_${name} ${LFE_FUZZ_SOURCE_DIR}/fuzz_${name}.cpp)
    lfe_fuzz_executable(fuzz_${name} ${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(lfe_fuzz_all fuzz_${name})
  endforeach()
  list(JOIN LFE_FUZZ_TARGETS "\n" lfe_fuzz_list)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz-targets.txt "${lfe_fuzz_list}\n")
else()
  # Every other host build (host, asan, coverage): the same properties over the committed seeds
  # and their prefixes (replay_main.cpp); and the seeds checked against the generator.
  foreach(name IN LISTS LFE_FUZZ_TARGETS)
    add_executable(fuzz_replay_${name} ${LFE_FUZZ_SOURCE_DIR}/fuzz_${name}.cpp
                                       ${LFE_FUZZ_SOURCE_DIR}/replay_main.cpp)
    lfe_fuzz_executable(fuzz_replay_${name} ${name})
    add_test(NAME fuzz.${name} COMMAND fuzz_replay_${name} ${LFE_FUZZ_SOURCE_DIR}/${name})
  endforeach()
  add_executable(lfe-fuzz-seeds ${LFE_FUZZ_SOURCE_DIR}/make_seeds.cpp)
  target_link_libraries(lfe-fuzz-seeds PRIVATE lfe_hal lfe_fsw)
  target_compile_options(lfe-fuzz-seeds PRIVATE -Wall -Wextra -Werror)
  add_test(NAME fuzz.seeds
           COMMAND ${LFE_FUZZ_SOURCE_DIR}/seeds_check.sh $<TARGET_FILE:lfe-fuzz-seeds>
                   ${LFE_FUZZ_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz-seeds ${LFE_FUZZ_TARGETS})
endif()
