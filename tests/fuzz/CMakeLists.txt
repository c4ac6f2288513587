# libFuzzer targets for the readers (configure with the `fuzz` preset: clang, ASan, UBSan).
# tests/fuzz/run.sh builds and runs them for a bounded time each.
foreach(kind olp pts robot byu)
  add_executable(olp_fuzz_${kind} fuzz_${kind}.cpp)
  target_link_libraries(olp_fuzz_${kind} PRIVATE olp::io olp::robots olp_warnings)
  target_link_options(olp_fuzz_${kind} PRIVATE -fsanitize=fuzzer)
endforeach()

# The Movemaster reader and the controller's run (movemaster), and the controller twin's line
# parser and its run, line by line (twin, engine/controller), both in the bundled pick-and-place
# cell (fuzz_cell.hpp).
foreach(kind movemaster twin)
  add_executable(olp_fuzz_${kind} fuzz_${kind}.cpp)
  target_link_libraries(olp_fuzz_${kind} PRIVATE olp::io olp::robots olp::movemaster
                        olp::controller olp_warnings)
  target_compile_definitions(olp_fuzz_${kind} PRIVATE OLP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(olp_fuzz_${kind} PRIVATE -fsanitize=fuzzer)
endforeach()
