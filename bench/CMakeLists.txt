find_package(benchmark 1.7 REQUIRED)
# One benchmark program per bench/*.cpp -> bench_<name>; each built -O3 (-march=native unless
# GKC_MARCH_NATIVE=OFF). A CTest smoke run checks each program starts and runs one case.
file(GLOB gkc_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS gkc_bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(bench_${name} ${source})
  target_link_libraries(bench_${name} PRIVATE gkc::gkc gkc::io benchmark::benchmark_main gkc_fast_flags)
  target_compile_definitions(bench_${name} PRIVATE GKC_DEFAULT_DATA_DIR="${GKC_DEFAULT_DATA_DIR}")
  if(GKC_BUILD_TESTS)
    add_test(NAME bench_smoke:${name}
             COMMAND bench_${name} --benchmark_min_time=0.0001 --benchmark_filter=.)
  endif()
endforeach()
