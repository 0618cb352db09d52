file(GLOB SEALDEC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(sealdec ${SEALDEC_CLI_SOURCES})
target_link_libraries(sealdec PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal
  CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
sealdec_warnings(sealdec)

# Benchmarks that write the README's tables (not run by the test suite).
add_executable(sealdec_bench bench/psb_bench.cpp)
target_link_libraries(sealdec_bench PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal
  CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
sealdec_warnings(sealdec_bench)
add_executable(sealdec_subdivide bench/subdivide.cpp)
target_link_libraries(sealdec_subdivide PRIVATE sealdec_io sealdec_core)
sealdec_warnings(sealdec_subdivide)

# TetGen alone, the floor the decomposition's time is measured against (large_meshes.py).
add_executable(sealdec_tetgen_floor bench/tetgen_floor.cpp)
target_link_libraries(sealdec_tetgen_floor PRIVATE sealdec_io sealdec_core sealdec_core_internal sealdec_tetgen CLI11::CLI11
  nlohmann_json::nlohmann_json)
sealdec_warnings(sealdec_tetgen_floor)

# Two threads over one on this machine, for arithmetic and for memory-bound work.
find_package(Threads REQUIRED)
add_executable(sealdec_core_scaling bench/core_scaling.cpp)
target_link_libraries(sealdec_core_scaling PRIVATE CLI11::CLI11 Threads::Threads)
sealdec_warnings(sealdec_core_scaling)

# The max-flow benchmark against Boost.Graph's boykov_kolmogorov_max_flow, which is header-only.
# Optional: without Boost.Graph's headers the target is skipped and all else builds.
# (On Debian they come with libboost1.74-dev, which libboost-iostreams-dev already pulls
# in for OpenVDB.)
find_package(Boost QUIET CONFIG)
find_path(SEALDEC_BOOST_GRAPH_INCLUDE_DIR boost/graph/boykov_kolmogorov_max_flow.hpp HINTS ${Boost_INCLUDE_DIRS})
if(Boost_FOUND AND TARGET Boost::headers
   AND EXISTS "${SEALDEC_BOOST_GRAPH_INCLUDE_DIR}/boost/graph/boykov_kolmogorov_max_flow.hpp")
  add_executable(sealdec_maxflow_bench bench/maxflow_bench.cpp)
  target_include_directories(sealdec_maxflow_bench SYSTEM PRIVATE ${SEALDEC_BOOST_GRAPH_INCLUDE_DIR})
  target_link_libraries(sealdec_maxflow_bench PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal
    CLI11::CLI11 Boost::headers)
  sealdec_warnings(sealdec_maxflow_bench)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Once inlined, GCC takes the edge iterator Boost keeps in a boost::optional for
    # maybe uninitialized (a false positive, in Boost's headers).
    target_compile_options(sealdec_maxflow_bench PRIVATE -Wno-maybe-uninitialized)
  endif()
else()
  message(STATUS "sealdec_maxflow_bench skipped: Boost.Graph's headers not found (boost/graph/boykov_kolmogorov_max_flow.hpp)")
endif()

# `cmake --install` puts the command-line tool beside the libraries' package. It finds the
# OpenVDB module relative to itself, in the build tree (tools/../<libdir>/sealdec) as when
# installed (bin/../<libdir>/sealdec).
include(GNUInstallDirs)
set_target_properties(sealdec PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}/sealdec"
  BUILD_WITH_INSTALL_RPATH ON)
install(TARGETS sealdec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
