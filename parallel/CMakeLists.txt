# sealdec_parallel: the oneTBB layer. The only library target that includes <tbb/...>.
file(GLOB SEALDEC_PARALLEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sealdec_parallel ${SEALDEC_PARALLEL_SOURCES})
add_library(sealdec::parallel ALIAS sealdec_parallel)
target_include_directories(sealdec_parallel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sealdec_parallel PUBLIC sealdec_core PRIVATE TBB::tbb $<BUILD_INTERFACE:sealdec_core_internal>)

# sealdec::sealdec: all three libraries, for sealdec/sealdec.h (the whole public API).
add_library(sealdec_sealdec INTERFACE)
add_library(sealdec::sealdec ALIAS sealdec_sealdec)
target_link_libraries(sealdec_sealdec INTERFACE sealdec_parallel sealdec_io sealdec_core)
sealdec_warnings(sealdec_parallel)

# Installed as sealdec::parallel, with the export set of all three libraries and the package
# config: find_package(sealdec) then gives sealdec::core, sealdec::io, sealdec::parallel and
# sealdec::sealdec (all three).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(sealdec_parallel PROPERTIES EXPORT_NAME parallel)
set_target_properties(sealdec_sealdec PROPERTIES EXPORT_NAME sealdec)
install(TARGETS sealdec_parallel sealdec_sealdec EXPORT sealdecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(SEALDEC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sealdec)
install(EXPORT sealdecTargets NAMESPACE sealdec:: FILE sealdecTargets.cmake
  DESTINATION ${SEALDEC_INSTALL_CMAKEDIR})

# What the config must find again: the imported targets the static libraries link privately
# (each is exported as $<LINK_ONLY:...>), read off the three targets' link lists.
set(SEALDEC_PACKAGE_DEPENDENCIES "")
foreach(library sealdec_core sealdec_io sealdec_parallel)
  get_target_property(links ${library} LINK_LIBRARIES)
  foreach(item IN LISTS links)
    foreach(pair "TBB::tbb=TBB COMPONENTS tbb" "PNG::PNG=PNG" "ZLIB::ZLIB=ZLIB"
                 "Threads::Threads=Threads" "Qhull::qhull_r=Qhull" "TinyGLTF::TinyGLTF=TinyGLTF")
      string(REPLACE "=" ";" pair "${pair}")
      list(GET pair 0 target)
      list(GET pair 1 call)
      if(item STREQUAL target AND NOT SEALDEC_PACKAGE_DEPENDENCIES MATCHES "${call}")
        string(APPEND SEALDEC_PACKAGE_DEPENDENCIES "sealdec_find_dependency(${call})\n")
      endif()
    endforeach()
  endforeach()
endforeach()
get_filename_component(SEALDEC_TETGEN_LIBRARY_DIR "${TETGEN_LIBRARY}" DIRECTORY)

configure_package_config_file(${PROJECT_SOURCE_DIR}/tools/cmake/sealdecConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sealdecConfig.cmake
  INSTALL_DESTINATION ${SEALDEC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sealdecConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sealdecConfig.cmake ${PROJECT_BINARY_DIR}/sealdecConfigVersion.cmake
  DESTINATION ${SEALDEC_INSTALL_CMAKEDIR})
