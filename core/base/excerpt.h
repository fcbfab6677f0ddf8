// How a message quotes what a user gave: a short excerpt, never the whole
// thing. A 100 MB joint name or JSON string echoed whole in an error would
// cost the host process its size again in every copy of the message, and bytes
// outside printable ASCII would garble the terminal that shows it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace posesketch {

// What a message shows of a user's token or value, at most.
constexpr std::size_t kMaxExcerptBytes = 40;

// The token in single quotes, cut after kMaxExcerptBytes with "...", bytes
// outside printable ASCII written \xNN: 'Hips', 'a\x00b', 'aaaa...'.
std::string quoted_excerpt(std::string_view token);

// The same without the quotes, for callers that quote otherwise.
std::string excerpt(std::string_view token);

}  // namespace posesketch
