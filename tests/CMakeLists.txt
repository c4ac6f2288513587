# One test executable for the whole tree. The test files mirror engine/ and robots/ file for
# file; a part of the engine adds its tests by appending to OLP_TEST_SOURCES.
find_package(GTest REQUIRED)
# The closed-form box-box distance is checked against FCL's own GJK.
find_package(fcl REQUIRED)
include(GoogleTest)

set(OLP_TEST_SOURCES
  core/error_test.cpp
  core/pose_test.cpp
  core/text_test.cpp
  robot/kinematics_test.cpp
  robot/robot_file_test.cpp
  robot/robot_model_test.cpp
  robots/jog_test.cpp
  robots/registry_test.cpp
  robots/robots_test.cpp
  robots/rvm1_ik_test.cpp
  robots/rvm1_pd_test.cpp
)

# engine/geometry and engine/io: meshes, the .olp and .pts files.
list(APPEND OLP_TEST_SOURCES geometry/mesh_test.cpp io/olp_file_test.cpp io/pts_file_test.cpp)

# engine/collision: FCL distances (checked against Bullet), the closed-form box-box distance
# (checked against FCL), the collision world.
list(APPEND OLP_TEST_SOURCES collision/distance_test.cpp collision/world_test.cpp)

# engine/path and the RV-M1's device code: splines, timing, held objects, dialects.
list(APPEND OLP_TEST_SOURCES path/path_test.cpp path/line_test.cpp path/motion_test.cpp
     robots/rvm1_dialects_test.cpp)

# engine/vet: the continuous check against dense sampling, expected contact, each stage, the
# controller's reading of the points, the sweep on several threads.
list(APPEND OLP_TEST_SOURCES vet/guarantee_test.cpp vet/trace_test.cpp contact/expected_test.cpp
  vet/stages_test.cpp vet/mesh_vet_test.cpp vet/controller_test.cpp vet/parallel_sweep_test.cpp)

# engine/movemaster: the robot's own programs read, run and read back from the exported code.
list(APPEND OLP_TEST_SOURCES movemaster/io_test.cpp movemaster/reader_test.cpp
  movemaster/run_test.cpp)

# engine/serial and engine/controller: the serial port over real pseudo-terminals, the
# controller twin.
list(APPEND OLP_TEST_SOURCES serial/serial_port_test.cpp controller/twin_test.cpp)

# Scene expectations (engine/report/expect).
list(APPEND OLP_TEST_SOURCES scenes/expect_test.cpp)

# engine/scene/html: the HTML report, parsed.
list(APPEND OLP_TEST_SOURCES scene/html_test.cpp report/report_test.cpp)

# engine/physics: settling after release.
list(APPEND OLP_TEST_SOURCES physics/physics_test.cpp physics/settler_test.cpp)

# engine/scene: the 3D view's scene document against the engine's poses.
list(APPEND OLP_TEST_SOURCES scene/scene_test.cpp)

# engine/studio: teaching by hand, without a server.
list(APPEND OLP_TEST_SOURCES studio/studio_test.cpp studio/commands_test.cpp studio/server_test.cpp)

# engine/devices: the devices of a cell in the .olp, on the program's clock, as a run's I/O.
# (Last, so that the batches of the files above stay as they are.)
list(APPEND OLP_TEST_SOURCES devices/device_test.cpp devices/clock_test.cpp
     devices/device_io_test.cpp)

# engine/robot/visual: what a link looks like (VISUAL) against what is checked.
list(APPEND OLP_TEST_SOURCES robot/visual_test.cpp)

add_executable(olp_tests ${OLP_TEST_SOURCES})
# GoogleTest, Eigen and the engine's headers parsed once per batch of test files, not per file.
set_target_properties(olp_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
# Tests that open the bundled scenes find them here.
target_compile_definitions(olp_tests PRIVATE OLP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(olp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(olp_tests PRIVATE olp::device_io olp::device_clock olp::movemaster olp::controller olp::serial olp::robots olp::io olp::collision
                      olp::collision_bullet_reference olp::vet olp::scene olp::viewer
                      olp::studio olp_studio_api GTest::gtest_main
                      fcl olp_warnings)
gtest_discover_tests(olp_tests DISCOVERY_TIMEOUT 60)

# The `olp` command, run as a user runs it: one ctest test per case of cli/cli_test.sh.
set(OLP_CLI_CASES
  fk_straight_out
  ik_round_trip
  ik_unreachable_exits_1
  bad_joint_count_exits_2
  unknown_model_exits_2
  version
  help
  info_pick_place
  info_devices
  path_devices
  vet_devices
  path_csv
  export_dialects
  export_pd_ambiguous
  vet_exit_codes
  studio_serves_and_stops
  vet_html_stdout
  movemaster_programs
  movemaster_io
)
foreach(case ${OLP_CLI_CASES})
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:olp> ${case})
endforeach()

# `olp send` against `olp controller` over pseudo-terminals (cli/send_test.sh), one a case.
set(OLP_SEND_CASES pick_place stored_programs refuses_failing error_at_command dropped_answer
    late_answer garbage_answer twin_killed robot_elsewhere interrupted basic_open_line)
foreach(case ${OLP_SEND_CASES})
  add_test(NAME cli.send.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/send_test.sh $<TARGET_FILE:olp> ${case})
  set_tests_properties(cli.send.${case} PROPERTIES TIMEOUT 60)
endforeach()

# Bad input and hostile use of the command (cli/hostile_test.sh), one ctest test a case.
set(OLP_HOSTILE_CASES
  output_keeps_mode
  output_through_symlink
  output_into_device
  output_into_pipe
  output_to_dev_stdout
  output_missing_folder
  stdout_full
  html_to_stdout
  outputs_all_or_none
  clearance_not_finite
  unknown_subcommand
  folder_as_cell
  relative_robot_path
  subnormal_numbers
  far_coordinates
  ik_fk_huge
  path_huge_joints
  path_csv_bounded
  cell_without_robot
  byu_index_out_of_range
  vet_deterministic
  vet_deterministic_devices
  physical_ranges
  fifo_inputs
  nul_in_a_word
  long_token
  not_utf8
  sweep_bounded
)
foreach(case ${OLP_HOSTILE_CASES})
  add_test(NAME cli.hostile.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_test.sh $<TARGET_FILE:olp> ${case})
endforeach()

# The bundled scenes against their expect.json, and `olp regress` itself on copies of two.
add_test(NAME scenes COMMAND $<TARGET_FILE:olp> regress ${PROJECT_SOURCE_DIR}/scenes
         --junit ${CMAKE_BINARY_DIR}/scenes-junit.xml)
add_test(NAME scenes.regress
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/regress_test.sh $<TARGET_FILE:olp>
                 ${PROJECT_SOURCE_DIR}/scenes)

# The documentation against the program (docs/testing.md, "The docs"): README.md's examples run
# and compared with what they show, its scenes table against each scene's expect.json, and the
# Markdown of README.md and docs/ (fences that close, links and images that exist).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.readme_examples
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_test.py
                 $<TARGET_FILE:olp> ${PROJECT_SOURCE_DIR} examples)
add_test(NAME docs.readme_scenes
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_test.py
                 $<TARGET_FILE:olp> ${PROJECT_SOURCE_DIR} scenes)
add_test(NAME docs.markdown
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/markdown_check.py
                 ${PROJECT_SOURCE_DIR})
# The layers (docs/layers.md): every #include of engine/, robots/ and tools/ into its own or a
# lower layer, no cycle; and the checker itself on trees with known faults.
add_test(NAME docs.layers
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/layers_test.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs.layers_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/layers_test.py --self-test)
# No function of engine/ or tools/ over 100 lines without a comment that says why.
add_test(NAME docs.long_functions
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/long_functions_test.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs.long_functions_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/long_functions_test.py
                 --self-test)

# assets/: its files are what assets/generate.py writes (the RV-M1's visual meshes, the
# scenes' shared parts, the materials), and the check finds a changed or missing file.
add_test(NAME assets.generated
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/assets/generate.py --check)
add_test(NAME assets.generated_self_test
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/assets/generate.py --self-test)

# Configuring without node: only the viewer's bundle needs it (engine/viewer/CMakeLists.txt).
# It checks CMake, not compiled code: the sanitizers' run of the suite leaves it out.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME build.no_node
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build/no_node_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/no_node)
endif()

# The studio's page in Debian's chromium, driven over the DevTools protocol by node (no npm
# package): teach the pick-and-place by hand, vet, save, two tabs in step.
find_program(OLP_NODE node)
find_program(OLP_CHROMIUM NAMES chromium chromium-browser)
if(OLP_NODE AND OLP_CHROMIUM)
  add_test(NAME studio.browser
           COMMAND ${OLP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/studio/browser_test.mjs
                   $<TARGET_FILE:olp> ${PROJECT_SOURCE_DIR})
  set_tests_properties(studio.browser PROPERTIES TIMEOUT 180 LABELS browser
                       ENVIRONMENT OLP_CHROMIUM=${OLP_CHROMIUM})
else()
  message(WARNING "node or chromium not found: the studio's browser test is not run")
endif()

if(OLP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The 3D report in a browser (web/test/browser_test.mjs): headless Chromium with software
# WebGL opens pages that `olp` writes and checks them through the view's test hook against
# the engine's poses (olp_engine_poses). Screenshots go to build/browser/.
add_executable(olp_engine_poses scene/engine_poses.cpp)
target_link_libraries(olp_engine_poses PRIVATE olp::robots olp::io olp::path olp::physics olp::movemaster
                      nlohmann_json::nlohmann_json olp_warnings)
# The view's primitive frames (web/src/frames.js) against the engine's Shape::X_GF, in node.
if(OLP_NODE)
  add_test(NAME web.frames
           COMMAND ${OLP_NODE} ${PROJECT_SOURCE_DIR}/web/test/frames_test.mjs
                   $<TARGET_FILE:olp_engine_poses>)
endif()
find_program(OLP_CHROMIUM NAMES chromium chromium-browser)
if(NOT OLP_CHROMIUM OR NOT EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/puppeteer-core/package.json)
  if(DEFINED ENV{CI})
    message(FATAL_ERROR "the browser tests need chromium and web/node_modules (puppeteer-core): "
                        "run tools/install-deps.sh")
  endif()
  message(WARNING "chromium or puppeteer-core missing: the browser tests are left out "
                  "(tools/install-deps.sh installs them)")
else()
  # name, cell, program, and --path for a page of `olp path` instead of `olp vet`.
  set(OLP_BROWSER_CASES
    "pallet|pallet/pallet.olp|pallet/pallet.pts|--max-bytes,2000000"
    "fixture_collision|faults/fixture-collision/fixture-collision.olp|faults/fixture-collision/fixture-collision.pts|"
    "crush|faults/crush/crush.olp|faults/crush/crush.pts|"
    "pulled_support|faults/pulled-support/pulled-support.olp|faults/pulled-support/pulled-support.pts|"
    "pick_place_path|pick-place/pick-place.olp|pick-place/pick-place.pts|--path"
    "movemaster_stop|movemaster/undefined-position/undefined-position.olp|movemaster/undefined-position/undefined-position.mvm|")
  foreach(c ${OLP_BROWSER_CASES})
    string(REPLACE "|" ";" parts "${c}")
    list(GET parts 0 name)
    list(GET parts 1 cell)
    list(GET parts 2 program)
    list(SUBLIST parts 3 -1 extra)
    string(REPLACE "," ";" extra "${extra}")
    add_test(NAME browser.${name}
             COMMAND ${OLP_NODE} ${PROJECT_SOURCE_DIR}/web/test/browser_test.mjs
                     --olp $<TARGET_FILE:olp> --poses $<TARGET_FILE:olp_engine_poses>
                     --chromium ${OLP_CHROMIUM} --out ${CMAKE_BINARY_DIR}/browser --name ${name}
                     --cell ${PROJECT_SOURCE_DIR}/scenes/${cell}
                     --program ${PROJECT_SOURCE_DIR}/scenes/${program} ${extra})
    set_tests_properties(browser.${name} PROPERTIES TIMEOUT 120 LABELS browser)
  endforeach()
  # The studio's 3D view over a real server: jogging, playback, findings, two tabs, measuring,
  # the workspace map (web/test/studio_test.mjs).
  add_test(NAME browser.studio_view
           COMMAND ${OLP_NODE} ${PROJECT_SOURCE_DIR}/web/test/studio_test.mjs
                   --olp $<TARGET_FILE:olp> --poses $<TARGET_FILE:olp_engine_poses>
                   --chromium ${OLP_CHROMIUM} --out ${CMAKE_BINARY_DIR}/browser
                   --scenes ${PROJECT_SOURCE_DIR}/scenes)
  set_tests_properties(browser.studio_view PROPERTIES TIMEOUT 300 LABELS browser)
endif()
