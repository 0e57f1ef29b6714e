cmake_minimum_required(VERSION 3.25)
project(gkc_consumer LANGUAGES CXX)
find_package(gkc CONFIG REQUIRED)
# The README's usage example, built against the installed package.
add_executable(consumer ${CMAKE_CURRENT_LIST_DIR}/../../examples/readme_usage.cpp)
target_link_libraries(consumer PRIVATE gkc::gkc)
