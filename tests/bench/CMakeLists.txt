# olp_bench: forward and closed-form inverse kinematics per call, and a numerical solver on
# the same targets for comparison; vetting against dense sampling; Bullet's broadphase against
# FCL's; the 3D view's scene document and page for the pallet task; a 10,000-line Movemaster program
# read and run, a Movemaster loop vetted against its points as a .pts, and the palletising cell
# with its devices against its boxes standing where they are picked. Not a test; run it by
# hand in a Release build. Dense sampling and FCL's broadphase
# live here, out of the engine.
find_package(benchmark REQUIRED)
find_package(fcl REQUIRED)
find_package(orocos_kdl REQUIRED)

add_executable(olp_bench kinematics_bench.cpp vet_bench.cpp studio_bench.cpp dense.cpp
               fcl_broadphase.cpp scene_bench.cpp movemaster_bench.cpp devices_bench.cpp)
target_compile_definitions(olp_bench PRIVATE OLP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(olp_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
# The package names its library but exports no target; link it by that name.
target_link_libraries(olp_bench PRIVATE olp::movemaster olp::device_io olp::robots olp::io olp::vet olp::studio olp_studio_api olp::scene olp::viewer fcl
                      benchmark::benchmark ${orocos_kdl_LIBRARIES}
                      olp_warnings)
