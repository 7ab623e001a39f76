# lfe_hal: ports (interfaces), the one CCSDS codec and the cycle runner. On-board code.
file(GLOB LFE_HAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp)
add_library(lfe_hal STATIC ${LFE_HAL_SOURCES})
target_include_directories(lfe_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfe_hal PUBLIC lfe_fsw PRIVATE lfe_flight_options)

# Host adapters (hal/host/): file-backed ports. Host rules (may allocate), not flight code.
if(LFE_BUILD_HOST)
  file(GLOB LFE_HAL_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
  add_library(lfe_hal_host STATIC ${LFE_HAL_HOST_SOURCES})
  target_include_directories(lfe_hal_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lfe_hal_host PUBLIC lfe_hal)
  target_compile_options(lfe_hal_host PRIVATE -Wall -Wextra -Werror)
endif()
