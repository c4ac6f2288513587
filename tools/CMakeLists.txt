add_executable(olp main.cpp common.cpp fk.cpp ik.cpp info.cpp path.cpp export.cpp vet.cpp regress.cpp
                   view.cpp)
target_compile_definitions(olp PRIVATE OLP_VERSION="${PROJECT_VERSION}")
target_link_libraries(olp PRIVATE olp::robots olp::io olp::vet olp::report_html olp::scene CLI11::CLI11
                      nlohmann_json::nlohmann_json olp_warnings)
