#include "engine/core/html_escape.hpp"

#include "engine/core/text.hpp"

namespace olp {

std::string htmlEscape(std::string_view text) {
  // Bytes that are not UTF-8 (a file name of Latin-1 bytes) become U+FFFD, as in the JSON.
  std::string s;
  while (const auto bad = invalidUtf8At(text)) {
    s.append(text.substr(0, *bad));
    s += "\xEF\xBF\xBD";
    text.remove_prefix(*bad + 1);
  }
  s.append(text);
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

}  // namespace olp
