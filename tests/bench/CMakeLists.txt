# olp_bench: forward and closed-form inverse kinematics per call, and a numerical solver on
# the same targets for comparison. Not a test; run it by hand in a Release build.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)

add_executable(olp_bench kinematics_bench.cpp)
target_include_directories(olp_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
# The package names its library but exports no target; link it by that name.
target_link_libraries(olp_bench PRIVATE olp::robots benchmark::benchmark ${orocos_kdl_LIBRARIES}
                      olp_warnings)
