#pragma once
// Text for HTML and XML markup: the one escaping the report's page and the viewer's pages share.

#include <string>
#include <string_view>

namespace olp {

/// `s` with & < > " ' replaced by their character references; bytes that are not UTF-8
/// become U+FFFD.
std::string htmlEscape(std::string_view s);

}  // namespace olp
