cmake_minimum_required(VERSION 3.25)
project(gkc_subdirectory_consumer LANGUAGES CXX)
# gkc from source, as add_subdirectory()/FetchContent use it: tests, benchmarks and examples
# default to OFF because gkc is not the top-level project.
add_subdirectory(${GKC_SOURCE_DIR} gkc)
if(GKC_BUILD_TESTS OR GKC_BUILD_BENCHMARKS OR GKC_BUILD_EXAMPLES)
  message(FATAL_ERROR "gkc's tests/benchmarks/examples must default to OFF in a subproject")
endif()
add_executable(consumer ${GKC_SOURCE_DIR}/examples/readme_usage.cpp)
target_link_libraries(consumer PRIVATE gkc::gkc)
