# The 3D view. The viewer (web/: three.js and our modules) is bundled
# by esbuild at build time and compiled in, so that a page works offline from the binary.
set(OLP_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
find_program(OLP_NODE node)
if(NOT OLP_NODE)
  message(FATAL_ERROR "node (Node.js) is missing: it bundles the 3D viewer in web/. "
                      "Run tools/install-deps.sh")
endif()
if(NOT EXISTS ${OLP_WEB_DIR}/node_modules/three/package.json
   OR NOT EXISTS ${OLP_WEB_DIR}/node_modules/esbuild/package.json)
  message(FATAL_ERROR "web/node_modules is missing or incomplete (three, esbuild): run "
                      "tools/install-deps.sh, or `npm ci` in web/")
endif()

file(GLOB OLP_WEB_SOURCES CONFIGURE_DEPENDS ${OLP_WEB_DIR}/src/*)
set(OLP_VIEWER_JS ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.js)
set(OLP_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp)
add_custom_command(
  OUTPUT ${OLP_VIEWER_JS}
  COMMAND ${OLP_NODE} ${OLP_WEB_DIR}/build.mjs ${OLP_VIEWER_JS}
  DEPENDS ${OLP_WEB_SOURCES} ${OLP_WEB_DIR}/build.mjs ${OLP_WEB_DIR}/package-lock.json
  WORKING_DIRECTORY ${OLP_WEB_DIR}
  COMMENT "Bundling the 3D viewer (esbuild)"
  VERBATIM)
add_custom_command(
  OUTPUT ${OLP_VIEWER_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${OLP_VIEWER_JS} -DOUT=${OLP_VIEWER_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${OLP_VIEWER_JS} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Compiling the 3D viewer into the binary"
  VERBATIM)
# One string literal of the whole bundle: longer than ISO C++ requires compilers to take.
set_source_files_properties(${OLP_VIEWER_CPP} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

olp_library(olp_viewer olp::viewer
  SOURCES viewer_assets.cpp ${OLP_VIEWER_CPP}
  DEPS olp::core nlohmann_json::nlohmann_json)
