#pragma once

#include <string>
#include <string_view>

namespace stitchlab {

// Appends `text` to `out` as the body of a JSON string (quotes, backslashes and control
// characters escaped; bytes >= 0x80 copied as they are, so UTF-8 stays UTF-8).
void AppendJsonEscaped(std::string_view text, std::string& out);

}  // namespace stitchlab
