# The Python module: the package python/sealdec around sealdec._core, a pybind11 extension
# that wraps the library and the CLI's run of a mesh (tools/cli/run_mesh.cpp and
# batch_run.cpp are compiled in, so that the module decomposes, reports and writes as the
# CLI does). Built for the Python the top-level CMakeLists.txt chose (the system's
# /usr/bin/python3 by default).
#
# In the build tree the package is assembled in <build>/python/sealdec (PYTHONPATH=<build>/python);
# `cmake --install` puts it into SEALDEC_PYTHON_INSTALL_DIR, its helpers (the OpenVDB module and
# the TetGen worker) in sealdec/_helpers beside _core, which finds them through its run path.
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE SEALDEC_NUMPY_MISSING
                OUTPUT_QUIET ERROR_QUIET)
if(SEALDEC_NUMPY_MISSING)
  message(WARNING "${Python3_EXECUTABLE} has no numpy, which the sealdec module needs at run time "
                  "(Debian: python3-numpy; tools/setup-deps installs it)")
endif()

# Where `cmake --install` puts the package: by default the interpreter's own site-packages
# folder relative to its prefix (Debian's /usr/bin/python3: lib/python3.11/dist-packages,
# which under the default prefix /usr/local is on its sys.path).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sys, sysconfig; p = sysconfig.get_path('platlib'); bases = [os.path.join(sys.prefix, 'local'), sys.prefix]; print(next((os.path.relpath(p, b) for b in bases if p.startswith(b + os.sep)), p))"
  OUTPUT_VARIABLE SEALDEC_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(SEALDEC_PYTHON_INSTALL_DIR "${SEALDEC_PYTHON_SITE}" CACHE STRING
    "Where cmake --install puts the Python package sealdec: relative to the prefix, or absolute")

set(SEALDEC_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(sealdec_python MODULE NO_EXTRAS
  src/module.cpp src/convert.cpp src/errors.cpp src/run.cpp
  ${PROJECT_SOURCE_DIR}/tools/cli/run_mesh.cpp ${PROJECT_SOURCE_DIR}/tools/cli/batch_run.cpp
  ${PROJECT_SOURCE_DIR}/tools/cli/memory_limit.cpp ${PROJECT_SOURCE_DIR}/tools/cli/exit_status.cpp
  ${PROJECT_SOURCE_DIR}/tools/cli/output_options.cpp)
target_link_libraries(sealdec_python PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal CLI11::CLI11
  nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(sealdec_python PRIVATE SEALDEC_VERSION="${PROJECT_VERSION}")
set_target_properties(sealdec_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SEALDEC_PYTHON_BUILD_DIR}/sealdec
  INSTALL_RPATH "$ORIGIN/_helpers")
sealdec_warnings(sealdec_python)
add_dependencies(sealdec_python sealdec_openvdb sealdec_tetgen_worker)

# The package's Python files, copied beside _core at every build.
file(GLOB_RECURSE SEALDEC_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  sealdec/*.py sealdec/*.pyi sealdec/py.typed)
set(SEALDEC_PYTHON_COPIES "")
foreach(file IN LISTS SEALDEC_PYTHON_FILES)
  add_custom_command(OUTPUT ${SEALDEC_PYTHON_BUILD_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${SEALDEC_PYTHON_BUILD_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file} VERBATIM)
  list(APPEND SEALDEC_PYTHON_COPIES ${SEALDEC_PYTHON_BUILD_DIR}/${file})
endforeach()
add_custom_target(sealdec_python_files ALL DEPENDS ${SEALDEC_PYTHON_COPIES})
add_dependencies(sealdec_python sealdec_python_files)

install(TARGETS sealdec_python LIBRARY DESTINATION ${SEALDEC_PYTHON_INSTALL_DIR}/sealdec COMPONENT python)
install(TARGETS sealdec_openvdb LIBRARY DESTINATION ${SEALDEC_PYTHON_INSTALL_DIR}/sealdec/_helpers COMPONENT python)
install(TARGETS sealdec_tetgen_worker RUNTIME DESTINATION ${SEALDEC_PYTHON_INSTALL_DIR}/sealdec/_helpers
  COMPONENT python)
install(DIRECTORY sealdec/ DESTINATION ${SEALDEC_PYTHON_INSTALL_DIR}/sealdec COMPONENT python
  FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi" PATTERN "py.typed" PATTERN "__pycache__" EXCLUDE)

# The pytest suite (python/tests), one ctest test per file, against the build tree's package.
if(SEALDEC_BUILD_TESTS)
  file(GLOB SEALDEC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  set(environment "PYTHONPATH=${SEALDEC_PYTHON_BUILD_DIR}" "PYTHONDONTWRITEBYTECODE=1"
      "SEALDEC_BUILD_DIR=${PROJECT_BINARY_DIR}" "SEALDEC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(TARGET sealdec)
    list(APPEND environment "SEALDEC_CLI=$<TARGET_FILE:sealdec>")
  endif()
  foreach(test IN LISTS SEALDEC_PYTHON_TESTS)
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME "python: ${name}" COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${test})
    set_tests_properties("python: ${name}" PROPERTIES ENVIRONMENT "${environment}" LABELS python TIMEOUT 900)
  endforeach()
endif()
