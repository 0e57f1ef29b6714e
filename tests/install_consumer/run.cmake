# Installs the gkc build tree into a scratch prefix and builds a consumer against it, or (with
# -DGKC_MODE=subdirectory) builds a consumer that pulls gkc in with add_subdirectory().
set(prefix ${GKC_WORK_DIR}/prefix)
file(REMOVE_RECURSE ${GKC_WORK_DIR})
if(GKC_MODE STREQUAL "subdirectory")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${GKC_SOURCE_DIR}/tests/install_consumer/subdirectory
                          -B ${GKC_WORK_DIR}/build -DGKC_SOURCE_DIR=${GKC_SOURCE_DIR}
                          -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring the add_subdirectory consumer failed (${rc})")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${GKC_WORK_DIR}/build RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the add_subdirectory consumer failed (${rc})")
  endif()
  execute_process(COMMAND ${GKC_WORK_DIR}/build/consumer RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the add_subdirectory consumer ran but failed (${rc})")
  endif()
  return()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${GKC_BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${GKC_SOURCE_DIR}/tests/install_consumer
                        -B ${GKC_WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
                        -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer against ${prefix} failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${GKC_WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
execute_process(COMMAND ${GKC_WORK_DIR}/build/consumer RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer ran but failed (${rc})")
endif()
