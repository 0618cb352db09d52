# Installs a built sealdec tree into a fresh prefix, then configures, builds and runs the
# example project in this folder against it. Run by ctest as
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DCXX=... -DBUILD_TYPE=... -P run.cmake
foreach(var BUILD_DIR WORK_DIR CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run.cmake needs -D${var}=...")
  endif()
endforeach()
if(BUILD_TYPE STREQUAL "")
  set(BUILD_TYPE Release)
endif()
set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${BUILD_TYPE}
                OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)
if(NOT EXISTS ${prefix}/bin/sealdec AND EXISTS ${BUILD_DIR}/tools)
  message(FATAL_ERROR "the install has no bin/sealdec")
endif()
# Only the prefix: the example must not see sealdec's source or build tree.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${build}
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX}
                        -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${build} --config ${BUILD_TYPE} COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${build}/package_example ${prefix} COMMAND_ERROR_IS_FATAL ANY)
# The installed command-line tool finds its OpenVDB module relative to itself.
if(EXISTS ${prefix}/bin/sealdec)
  execute_process(COMMAND ${prefix}/bin/sealdec shape box -o ${WORK_DIR}/box.off COMMAND_ERROR_IS_FATAL ANY)
endif()
