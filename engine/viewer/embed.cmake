# Turns the web bundle into a C++ source file: cmake -DIN=bundle.js -DOUT=bundle.cpp -P embed.cmake
# The bundle becomes one raw string literal; the page inlines it in a <script> element, so it
# must not contain the literal's delimiter, "</script" or "]]>" (esbuild writes ASCII).
file(READ "${IN}" content)
foreach(bad ")olpjs\"" "</script" "]]>")
  string(FIND "${content}" "${bad}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "embed.cmake: ${IN} contains '${bad}' at ${at}; it cannot be inlined")
  endif()
endforeach()
file(WRITE "${OUT}.tmp" "// Generated from the web bundle by engine/viewer/embed.cmake; do not edit.\n"
  "#include <string_view>\n"
  "namespace olp::scene {\n"
  "extern const std::string_view kViewerBundle;\n"
  "const std::string_view kViewerBundle = R\"olpjs(${content})olpjs\";\n"
  "}  // namespace olp::scene\n")
file(RENAME "${OUT}.tmp" "${OUT}")
