# libFuzzer targets for the readers (configure with the `fuzz` preset: clang, ASan, UBSan).
# tests/fuzz/run.sh builds and runs them for a bounded time each.
foreach(kind olp pts robot byu)
  add_executable(olp_fuzz_${kind} fuzz_${kind}.cpp)
  target_link_libraries(olp_fuzz_${kind} PRIVATE olp::io olp::robots olp_warnings)
  target_link_options(olp_fuzz_${kind} PRIVATE -fsanitize=fuzzer)
endforeach()
