# One program per examples/*.cpp. Examples stay thin: the logic is in the headers.
file(GLOB gkc_example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS gkc_example_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE gkc::gkc gkc::io gkc_dev_flags gkc_fast_flags)
  target_compile_definitions(${name} PRIVATE GKC_DEFAULT_DATA_DIR="${GKC_DEFAULT_DATA_DIR}")
  if(GKC_BUILD_TESTS)
    # Every example must run to completion on built-in data with no arguments.
    add_test(NAME example:${name} COMMAND ${name})
  endif()
endforeach()
