# Robot models: each folder holds a .robot file and the model's own code. The .robot files are
# compiled into the library too, so `olp` finds its models wherever it is installed.
set(OLP_BUILTIN_ROBOTS rvm1)
set(_entries "")
foreach(model ${OLP_BUILTIN_ROBOTS})
  set(_file ${CMAKE_CURRENT_SOURCE_DIR}/${model}/${model}.robot)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
  file(READ ${_file} _text)
  string(APPEND _entries "  {\"${model}\", R\"olp_robot(${_text})olp_robot\"},\n")
endforeach()
# The assets the built-in models' VISUAL sections name, by their path from the project's root.
file(GLOB _assets RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/assets/rvm1/*.byu ${PROJECT_SOURCE_DIR}/assets/materials.txt)
set(_asset_entries "")
foreach(asset ${_assets})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${asset})
  file(READ ${PROJECT_SOURCE_DIR}/${asset} _text)
  string(APPEND _asset_entries "  {\"${asset}\", R\"olp_asset(${_text})olp_asset\"},\n")
endforeach()
configure_file(builtin_models.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_models.cpp @ONLY)

olp_library(olp_robots olp::robots
  SOURCES robots.cpp registry.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_models.cpp
          rvm1/model.cpp rvm1/ik.cpp rvm1/pd.cpp rvm1/dialects.cpp jog.cpp
  DEPS olp::robot olp::path)
