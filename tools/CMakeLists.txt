# What the subcommands share, a library so that the studio's server and its tests use it too.
add_library(olp_cli_common STATIC common.cpp)
target_include_directories(olp_cli_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(olp_cli_common PUBLIC olp::device_io olp::movemaster olp::robots olp::io olp::path olp::report CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE olp_warnings)

add_subdirectory(studio)

add_executable(olp main.cpp fk.cpp ik.cpp info.cpp path.cpp export.cpp vet.cpp regress.cpp
               studio.cpp view.cpp send.cpp controller.cpp)
target_compile_definitions(olp PRIVATE OLP_VERSION="${PROJECT_VERSION}")
# Each subcommand includes CLI11 and nlohmann-json, header-only and slow to compile: compiled a
# few files at a time, they are parsed and their inline functions generated once per batch.
set_target_properties(olp PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
target_link_libraries(olp PRIVATE olp_cli_common olp_studio_api olp::robots olp::io olp::vet
                      olp::scene olp::viewer olp::controller olp::serial CLI11::CLI11 nlohmann_json::nlohmann_json olp_warnings)
