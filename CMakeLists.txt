cmake_minimum_required(VERSION 3.22)
project(olp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(OLP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(OLP_BUILD_TESTS "Build the tests" ON)
option(OLP_BUILD_BENCHMARKS "Build the benchmark target" ON)
option(OLP_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

# Every olp target gets the same warnings; CI turns them into errors.
add_library(olp_warnings INTERFACE)
target_compile_options(olp_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${OLP_WARNINGS_AS_ERRORS}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Bullet in double precision (workcell coordinates are in mm): the package's float64 build,
# found by its config file wherever the system keeps it. Its config sets variables only, so
# one interface target carries its headers and definitions to the two parts that use it.
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)
add_library(olp_bullet INTERFACE)
foreach(dir IN LISTS BULLET_INCLUDE_DIRS)
  if(NOT IS_ABSOLUTE "${dir}")
    set(dir "${BULLET_ROOT_DIR}/${dir}")
  endif()
  target_include_directories(olp_bullet SYSTEM INTERFACE "${dir}")
endforeach()
target_compile_definitions(olp_bullet INTERFACE ${BULLET_DEFINITIONS})
# The studio's server: websocketpp and standalone asio, header-only (tools/studio).
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)

# olp_library(NAME ALIAS SOURCES... DEPS ...): one library per engine part, compiled a few files
# at a time (a unity build: Eigen's, FCL's and Bullet's headers parsed once per batch; the
# engine builds in 60 % of the time it takes file by file).
function(olp_library name alias)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  add_library(${alias} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE olp_warnings)
endfunction()

add_subdirectory(engine)
add_subdirectory(robots)
add_subdirectory(tools)

if(OLP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OLP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
