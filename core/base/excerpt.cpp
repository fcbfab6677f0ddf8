#include "base/excerpt.h"

namespace posesketch {

std::string excerpt(std::string_view token) {
    static const char digits[] = "0123456789abcdef";
    std::string out;
    for (std::size_t i = 0; i < token.size() && i < kMaxExcerptBytes; ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += char(c);
        } else {
            out += "\\x";
            out += digits[c >> 4];
            out += digits[c & 15];
        }
    }
    if (token.size() > kMaxExcerptBytes) out += "...";
    return out;
}

std::string quoted_excerpt(std::string_view token) { return "'" + excerpt(token) + "'"; }

}  // namespace posesketch
