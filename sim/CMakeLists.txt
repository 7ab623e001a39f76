# Host tools. Host rules: exceptions, heap and the standard library are fine here.
# lfe_sim_core: the host-side library the tools and the tests share.
file(GLOB LFE_SIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
if(LFE_SIM_CORE_SOURCES)
  add_library(lfe_sim_core STATIC ${LFE_SIM_CORE_SOURCES})
  target_compile_options(lfe_sim_core PRIVATE -Wall -Wextra -Werror)
  set(lfe_sim_scope PUBLIC)
else()
  add_library(lfe_sim_core INTERFACE)
  set(lfe_sim_scope INTERFACE)
endif()
target_include_directories(lfe_sim_core ${lfe_sim_scope} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfe_sim_core ${lfe_sim_scope} lfe_hal_host lfe_hal lfe_fsw)
