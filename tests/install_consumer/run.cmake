# Builds and runs a tiny consumer of gkc: against the build tree installed into a scratch prefix
# (default), or pulling gkc in with add_subdirectory() (-DGKC_MODE=subdirectory).
file(REMOVE_RECURSE ${GKC_WORK_DIR})

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
endfunction()

if(GKC_MODE STREQUAL "subdirectory")
  set(consumer_source ${GKC_SOURCE_DIR}/tests/install_consumer/subdirectory)
  set(consumer_args -DGKC_SOURCE_DIR=${GKC_SOURCE_DIR})
else()
  set(prefix ${GKC_WORK_DIR}/prefix)
  run_step("cmake --install into ${prefix}" ${CMAKE_COMMAND} --install ${GKC_BUILD_DIR} --prefix ${prefix})
  set(consumer_source ${GKC_SOURCE_DIR}/tests/install_consumer)
  set(consumer_args -DCMAKE_PREFIX_PATH=${prefix})
endif()

run_step("configuring the ${GKC_MODE} consumer"
         ${CMAKE_COMMAND} -S ${consumer_source} -B ${GKC_WORK_DIR}/build ${consumer_args}
         -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
run_step("building the ${GKC_MODE} consumer" ${CMAKE_COMMAND} --build ${GKC_WORK_DIR}/build)
run_step("running the ${GKC_MODE} consumer" ${GKC_WORK_DIR}/build/consumer)
