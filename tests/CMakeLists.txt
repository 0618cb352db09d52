find_package(doctest REQUIRED)
include(doctest)
file(GLOB SEALDEC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(sealdec_tests main.cpp ${SEALDEC_TEST_SOURCES})
# Tests may reach core's internals (sealdec_core_internal) and io's (io/src).
target_link_libraries(sealdec_tests PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal
  doctest::doctest TBB::tbb nlohmann_json::nlohmann_json)
target_include_directories(sealdec_tests PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
# Tests that read the Princeton meshes look here and skip when the folder is absent.
target_compile_definitions(sealdec_tests PRIVATE
  SEALDEC_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  SEALDEC_OPENVDB_MODULE_FILE="$<TARGET_FILE:sealdec_openvdb>"
  SEALDEC_TETGEN_WORKER_FILE="$<TARGET_FILE:sealdec_tetgen_worker>"
  SEALDEC_OPENVDB_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/sealdec/$<TARGET_FILE_NAME:sealdec_openvdb>")
# CLI tests run the real executable.
if(TARGET sealdec)
  add_dependencies(sealdec_tests sealdec)
  target_compile_definitions(sealdec_tests PRIVATE SEALDEC_CLI="$<TARGET_FILE:sealdec>")
endif()
sealdec_warnings(sealdec_tests)
# Tests that measure the release build's memory (sanitizers multiply it) skip on this.
if(SEALDEC_SANITIZE)
  target_compile_definitions(sealdec_tests PRIVATE SEALDEC_SANITIZED=1)
endif()
doctest_discover_tests(sealdec_tests)

# The installed CMake package: install this build into a temporary prefix, then configure,
# build and run tests/package (find_package(sealdec)) against it. Not in sanitizer builds:
# their static libraries need the sanitizer runtimes, which a consumer does not link.
if(NOT SEALDEC_SANITIZE)
  add_test(NAME "package: find_package(sealdec) from an installed tree builds and runs a decomposition"
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-test
      -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=$<CONFIG>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)
  set_tests_properties("package: find_package(sealdec) from an installed tree builds and runs a decomposition"
    PROPERTIES LABELS package TIMEOUT 1200)
endif()

# The viewer page (sealdec view) in headless Chromium: tests/browser/run.sh installs
# Debian's chromium when it is missing, writes a page with the project's code and checks
# it over the DevTools protocol. Off by default; run with: ctest -L browser.
option(SEALDEC_BROWSER_TESTS "Test the HTML viewer in headless Chromium (installs chromium if missing)" OFF)
if(SEALDEC_BROWSER_TESTS)
  add_executable(sealdec_view_page browser/make_view_page.cpp)
  target_link_libraries(sealdec_view_page PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal TBB::tbb)
  sealdec_warnings(sealdec_view_page)
  add_test(NAME browser_view
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh $<TARGET_FILE:sealdec_view_page>
            ${CMAKE_CURRENT_BINARY_DIR}/browser_view)
  set_tests_properties(browser_view PROPERTIES LABELS browser TIMEOUT 900)
endif()
