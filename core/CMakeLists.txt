# sealdec_core: sequential geometry and the decomposition's algorithms.
# No file I/O, no threads, no printing.
# Sources: one folder per phase of the pipeline under src/ (check, repair, tet, cut, parts,
# segment, verify, openvdb, util); the OpenVDB module's own source is built apart below.
file(GLOB_RECURSE SEALDEC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM SEALDEC_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/openvdb/openvdb_module.cpp)
add_library(sealdec_core ${SEALDEC_CORE_SOURCES})
add_library(sealdec::core ALIAS sealdec_core)
target_include_directories(sealdec_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(sealdec_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The internal headers beside the sources (src/decompose_steps.h, src/cut/maxflow.h,
# src/util/timing.h, ...), for the targets of this build that use core's internals: the
# task tree (parallel/), io, the CLI, the tests and the benchmarks. Never installed; link
# it as $<BUILD_INTERFACE:sealdec_core_internal> from an installed target.
add_library(sealdec_core_internal INTERFACE)
target_include_directories(sealdec_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sealdec_core PUBLIC cxx_std_20)
# TetGen and Eigen only in the build tree: Eigen is header-only, and an installed static
# sealdec_core gets TetGen's library from the imported target sealdec::tetgen that the
# package config (tools/cmake/sealdecConfig.cmake.in) makes.
target_link_libraries(sealdec_core PRIVATE $<BUILD_INTERFACE:sealdec_tetgen> $<BUILD_INTERFACE:Eigen3::Eigen>
  Qhull::qhull_r ${CMAKE_DL_LIBS})
target_link_libraries(sealdec_core INTERFACE $<INSTALL_INTERFACE:$<LINK_ONLY:sealdec::tetgen>>)
sealdec_warnings(sealdec_core)

# libsealdec_openvdb.so: every OpenVDB call (built-in shapes, voxel repair, voxel check),
# loaded by core with dlopen on first use (src/openvdb/openvdb_loader.cpp), so that a program
# which never needs them does not pay for loading OpenVDB (about 60 ms at every start).
# The loader looks for it along the library search path of the program (or library) core
# is linked into: in the build tree every target has this folder in its run path
# (CMAKE_BUILD_RPATH, appended to in the top CMakeLists.txt); the installed sealdec carries
# $ORIGIN/../<libdir>/sealdec, and programs linked against the installed package get
# <prefix>/<libdir>/sealdec from sealdec::core.
include(GNUInstallDirs)
add_library(sealdec_openvdb MODULE src/openvdb/openvdb_module.cpp)
target_include_directories(sealdec_openvdb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sealdec_openvdb PRIVATE OpenVDB::openvdb)
# Default symbol visibility (no CXX_VISIBILITY_PRESET): OpenVDB's templates instantiated
# here must be the same objects as those of libopenvdb (openvdb::initialize() crashes
# when they are hidden).
set_target_properties(sealdec_openvdb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SEALDEC_MODULE_OUTPUT_DIR})
sealdec_warnings(sealdec_openvdb)
add_dependencies(sealdec_core sealdec_openvdb)
target_compile_definitions(sealdec_core PRIVATE
  SEALDEC_OPENVDB_MODULE_NAME="$<TARGET_FILE_NAME:sealdec_openvdb>"
  SEALDEC_HELPER_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/sealdec")
target_link_options(sealdec_core INTERFACE
  "$<INSTALL_INTERFACE:LINKER:-rpath$<COMMA>$<INSTALL_PREFIX>/${CMAKE_INSTALL_LIBDIR}/sealdec>")
install(TARGETS sealdec_openvdb LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sealdec)

# sealdec-tetgen: TetGen in a process of its own (worker/tetgen_worker.cpp), run by
# tetrahedralize() from the same folders as the module, so that an input TetGen crashes
# on ends the worker, not the caller. Without it tetrahedralize() calls TetGen in-process.
add_executable(sealdec_tetgen_worker worker/tetgen_worker.cpp)
target_link_libraries(sealdec_tetgen_worker PRIVATE sealdec_tetgen sealdec_core_internal)
set_target_properties(sealdec_tetgen_worker PROPERTIES OUTPUT_NAME sealdec-tetgen
  RUNTIME_OUTPUT_DIRECTORY ${SEALDEC_MODULE_OUTPUT_DIR})
sealdec_warnings(sealdec_tetgen_worker)
add_dependencies(sealdec_core sealdec_tetgen_worker)
install(TARGETS sealdec_tetgen_worker RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/sealdec)

# Installed as sealdec::core (parallel/CMakeLists.txt installs the export set and config).
set_target_properties(sealdec_core PROPERTIES EXPORT_NAME core)
install(TARGETS sealdec_core EXPORT sealdecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# include/ holds the public headers only: the internal ones live beside their sources.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
