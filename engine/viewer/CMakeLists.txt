# The 3D view's script and pages (viewer_assets.hpp). The viewer (web/: three.js and our
# modules) is bundled by esbuild and compiled in, so that a page works offline from the binary.
# Only this target needs node: the rest of the engine configures and builds without it, and
# with OLP_VIEWER_BUNDLE (a bundle written by `node web/build.mjs FILE` elsewhere) nothing does.
set(OLP_VIEWER_BUNDLE "" CACHE FILEPATH
    "a prebuilt viewer bundle (node web/build.mjs FILE) to compile in instead of bundling web/")
set(OLP_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(OLP_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp)

if(OLP_VIEWER_BUNDLE)
  if(NOT EXISTS ${OLP_VIEWER_BUNDLE})
    message(FATAL_ERROR "OLP_VIEWER_BUNDLE: ${OLP_VIEWER_BUNDLE} does not exist")
  endif()
  set(OLP_VIEWER_JS ${OLP_VIEWER_BUNDLE})
else()
  set(OLP_VIEWER_JS ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.js)
  find_program(OLP_NODE node)
  set(_missing "")
  if(NOT OLP_NODE OR NOT EXISTS "${OLP_NODE}")
    set(_missing "node (Node.js) is missing")
  elseif(NOT EXISTS ${OLP_WEB_DIR}/node_modules/three/package.json
         OR NOT EXISTS ${OLP_WEB_DIR}/node_modules/esbuild/package.json)
    set(_missing "web/node_modules is missing or incomplete (three, esbuild)")
  endif()
  file(GLOB OLP_WEB_SOURCES CONFIGURE_DEPENDS ${OLP_WEB_DIR}/src/*)
  if(_missing STREQUAL "")
    add_custom_command(
      OUTPUT ${OLP_VIEWER_JS}
      COMMAND ${OLP_NODE} ${OLP_WEB_DIR}/build.mjs ${OLP_VIEWER_JS}
      DEPENDS ${OLP_WEB_SOURCES} ${OLP_WEB_DIR}/build.mjs ${OLP_WEB_DIR}/package-lock.json
      WORKING_DIRECTORY ${OLP_WEB_DIR}
      COMMENT "Bundling the 3D viewer (esbuild)"
      VERBATIM)
  else()
    # The engine's libraries still build; the viewer, and what links it, stops here.
    set(_how "run tools/install-deps.sh (or `npm ci` in web/), or set OLP_VIEWER_BUNDLE")
    message(WARNING "${_missing}: the 3D viewer (olp::viewer, and `olp` with it) cannot be "
                    "built; ${_how}")
    add_custom_command(
      OUTPUT ${OLP_VIEWER_JS}
      COMMAND ${CMAKE_COMMAND} -E echo "${_missing}: the 3D viewer cannot be bundled; ${_how}"
      COMMAND ${CMAKE_COMMAND} -E false
      VERBATIM)
  endif()
endif()

add_custom_command(
  OUTPUT ${OLP_VIEWER_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${OLP_VIEWER_JS} -DOUT=${OLP_VIEWER_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${OLP_VIEWER_JS} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Compiling the 3D viewer into the binary"
  VERBATIM)
add_custom_target(olp_viewer_bundle DEPENDS ${OLP_VIEWER_CPP})
# One string literal of the whole bundle: longer than ISO C++ requires compilers to take.
set_source_files_properties(${OLP_VIEWER_CPP} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

olp_library(olp_viewer olp::viewer
  SOURCES viewer_assets.cpp ${OLP_VIEWER_CPP}
  DEPS olp::core olp::report nlohmann_json::nlohmann_json)
add_dependencies(olp_viewer olp_viewer_bundle)
