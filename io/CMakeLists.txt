# sealdec_io: mesh, label and report files in and out.
# Mesh formats in src/, pictures in src/picture/ (the rasterizer, PNG), the HTML viewer in
# src/viewer/.
file(GLOB_RECURSE SEALDEC_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The viewer's JavaScript (src/viewer/viewer.js) as a C++ string, written at configure time
# and again whenever viewer.js changes.
set(SEALDEC_VIEWER_JS_FILE ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer/viewer.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SEALDEC_VIEWER_JS_FILE})
file(READ ${SEALDEC_VIEWER_JS_FILE} SEALDEC_VIEWER_JS)
if(SEALDEC_VIEWER_JS MATCHES "\\)viewer_js\"")
  message(FATAL_ERROR "viewer.js must not contain the raw string's delimiter )viewer_js\"")
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/viewer/viewer_script.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp @ONLY)
add_library(sealdec_io ${SEALDEC_IO_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp)
add_library(sealdec::io ALIAS sealdec_io)
target_include_directories(sealdec_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# nlohmann_json is header-only: a build-tree dependency only, so the installed package needs no JSON package.
target_link_libraries(sealdec_io PUBLIC sealdec_core PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
  $<BUILD_INTERFACE:sealdec_core_internal>)
target_include_directories(sealdec_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
sealdec_warnings(sealdec_io)
# PNG pictures of decompositions (png_io.cpp): Debian's libpng-dev.
find_package(PNG REQUIRED)
target_link_libraries(sealdec_io PRIVATE PNG::PNG)
# glTF binary files (gltf.cpp): Debian's libtinygltf-dev, a shared library with tinygltf's code.
target_link_libraries(sealdec_io PRIVATE TinyGLTF::TinyGLTF)

# Installed as sealdec::io.
include(GNUInstallDirs)
set_target_properties(sealdec_io PROPERTIES EXPORT_NAME io)
install(TARGETS sealdec_io EXPORT sealdecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
