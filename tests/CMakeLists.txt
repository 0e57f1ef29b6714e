find_package(Catch2 2.13 REQUIRED)
option(GKC_UNITY_TESTS "Compile each module's tests as one translation unit" ON)
include(Catch)

# One Catch2 main, compiled once.
add_library(gkc_catch_main OBJECT catch_main.cpp)
target_link_libraries(gkc_catch_main PUBLIC Catch2::Catch2)

# One test executable per module folder: tests/<module>/*.cpp -> gkc_test_<module>.
# A module's tests are found by folder, so adding a module needs no edit here.
file(GLOB gkc_test_modules LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module IN LISTS gkc_test_modules)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module} OR module STREQUAL "install_consumer")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  set(target gkc_test_${module})
  add_executable(${target} ${sources} $<TARGET_OBJECTS:gkc_catch_main>)
  target_link_libraries(${target} PRIVATE gkc::gkc gkc::io Catch2::Catch2 gkc_dev_flags)
  # One translation unit per module: the Eigen/Catch2 headers and their template instantiations
  # are compiled once per module instead of once per file, roughly halving CI build time.
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${GKC_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 0)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    GKC_DEFAULT_DATA_DIR="${GKC_DEFAULT_DATA_DIR}"
    GKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Tests that need ../shared/data print "GKC_SKIP" and return when it is absent;
  # CTest then reports them as skipped rather than passed.
  catch_discover_tests(${target} TEST_PREFIX "${module}:" PROPERTIES SKIP_REGULAR_EXPRESSION "GKC_SKIP")
endforeach()

# The fast paths once more at -O3 -march=native: the tests above are built for the baseline
# ISA, so this is what checks the AVX-512 (or AVX2) specialisations of core/simd.hpp and the
# many-pairs loops against the naive reference and finite differences on this machine.
if(GKC_MARCH_NATIVE)
  add_executable(gkc_test_core_native core/test_simd.cpp core/test_set_correlation.cpp
                                      $<TARGET_OBJECTS:gkc_catch_main>)
  target_link_libraries(gkc_test_core_native PRIVATE gkc::gkc Catch2::Catch2 gkc_dev_flags)
  # -march=native alone, not gkc_fast_flags' -O3: the build type's optimisation level applies, so
  # the sanitizer build compiles it at -O1 (at -O3 under ASan it was the slowest target, 5 min).
  target_compile_options(gkc_test_core_native PRIVATE -march=native)
  set_target_properties(gkc_test_core_native PROPERTIES UNITY_BUILD ${GKC_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 0)
  target_include_directories(gkc_test_core_native PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(gkc_test_core_native TEST_PREFIX "core_native:")
endif()

# The installed package works: install into a scratch prefix, then configure and
# build a tiny consumer with find_package(gkc CONFIG REQUIRED).
add_test(NAME install:consumer_builds
  COMMAND ${CMAKE_COMMAND}
    -DGKC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DGKC_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DGKC_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
add_test(NAME install:add_subdirectory_builds
  COMMAND ${CMAKE_COMMAND}
    -DGKC_MODE=subdirectory
    -DGKC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DGKC_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory_consumer
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
