cmake_minimum_required(VERSION 3.20)
project(sealdec VERSION 0.1.0 LANGUAGES CXX)

# Tests and tools are built by default only when sealdec is the top-level project,
# so that a parent project embedding it pays for the library alone.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SEALDEC_TOPLEVEL ON)
else()
  set(SEALDEC_TOPLEVEL OFF)
endif()
option(SEALDEC_BUILD_TESTS "Build the doctest suite" ${SEALDEC_TOPLEVEL})
option(SEALDEC_BUILD_TOOLS "Build the sealdec command-line tool" ${SEALDEC_TOPLEVEL})
option(SEALDEC_STRICT "Treat compiler warnings as errors" OFF)
# Sanitizers for every target, e.g. "address;undefined" or "thread" (tools/sanitize).
set(SEALDEC_SANITIZE "" CACHE STRING "Sanitizers for every target: address;undefined or thread")
# libFuzzer targets in tests/fuzz (tools/fuzz); needs clang.
option(SEALDEC_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(SEALDEC_SANITIZE)
  list(JOIN SEALDEC_SANITIZE "," SEALDEC_SANITIZE_LIST)
  # Undefined behaviour ends the program, so a test or fuzzer that hits it fails.
  add_compile_options(-fsanitize=${SEALDEC_SANITIZE_LIST} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SEALDEC_SANITIZE_LIST})
  if("undefined" IN_LIST SEALDEC_SANITIZE)
    # Alignment reports stay suppressible, for tests/ubsan.supp (a oneTBB header's sentinel).
    add_compile_options(-fsanitize-recover=alignment)
  endif()
endif()
if(SEALDEC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEALDEC_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Coverage feedback from the libraries too; the fuzz targets link libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Where every program of the build tree finds the OpenVDB module that core loads
# (core/CMakeLists.txt).
include(GNUInstallDirs)
set(SEALDEC_MODULE_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/sealdec)
list(APPEND CMAKE_BUILD_RPATH ${SEALDEC_MODULE_OUTPUT_DIR})

# All dependencies come from Debian packages (tools/setup-deps installs them);
# nothing is downloaded at configure or build time.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(TBB REQUIRED COMPONENTS tbb)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# FindOpenVDB.cmake sets BUILD_SHARED_LIBS ON for its caller; keep the project's own choice.
set(SEALDEC_SAVED_SHARED_LIBS ${BUILD_SHARED_LIBS})
find_package(OpenVDB REQUIRED)
set(BUILD_SHARED_LIBS ${SEALDEC_SAVED_SHARED_LIBS})
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Convex hulls (core/src/convex_hull.cpp): qhull's reentrant library, Debian's libqhull-dev.
find_package(Qhull REQUIRED)
# glTF binary output and its reader (io/src/gltf.cpp): Debian's libtinygltf-dev.
find_package(TinyGLTF REQUIRED)

# TetGen (libtet1.5-dev) ships a header and a shared library but no CMake config.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
add_library(sealdec_tetgen INTERFACE)
target_include_directories(sealdec_tetgen SYSTEM INTERFACE ${TETGEN_INCLUDE_DIR})
target_link_libraries(sealdec_tetgen INTERFACE ${TETGEN_LIBRARY})
# The library API (tetrahedralize(char*, ...), terminatetetgen throwing) needs TETLIBRARY.
target_compile_definitions(sealdec_tetgen INTERFACE TETLIBRARY)

function(sealdec_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(SEALDEC_STRICT)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(parallel)
if(SEALDEC_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(SEALDEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module (python/), on by default when Python 3's headers and pybind11 are found,
# for the system's /usr/bin/python3 unless Python3_EXECUTABLE names another: a python3 first
# on PATH (pyenv, a virtualenv) lacks Debian's python3-numpy and python3-distributed. Not in
# sanitizer or fuzzing builds, whose instrumented code an uninstrumented Python cannot load.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 the module sealdec is built for")
endif()
set(SEALDEC_PYTHON_DEFAULT OFF)
if(NOT SEALDEC_SANITIZE AND NOT SEALDEC_FUZZ)
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 QUIET CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(SEALDEC_PYTHON_DEFAULT ON)
  endif()
endif()
option(SEALDEC_PYTHON "Build the Python module sealdec (python/); needs Python 3's headers and pybind11"
       ${SEALDEC_PYTHON_DEFAULT})
if(SEALDEC_PYTHON)
  add_subdirectory(python)
elseif(SEALDEC_BUILD_TESTS)
  # The pytest suite needs the module: say so in the test report instead of leaving it out.
  add_test(NAME "python: the module was not built (SEALDEC_PYTHON=OFF)"
           COMMAND sh -c "echo 'skipped: configure with -DSEALDEC_PYTHON=ON (pybind11-dev, python3-dev)'; exit 77")
  set_tests_properties("python: the module was not built (SEALDEC_PYTHON=OFF)" PROPERTIES SKIP_RETURN_CODE 77
                       LABELS python)
endif()
if(SEALDEC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
