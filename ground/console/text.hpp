// Text from outside the console (event texts and ack reasons off the network, command lines of
// a script, names read from files) made safe to show on a terminal, in a log, a recording or
// the JSON summary. The one place the console decides what may reach a screen.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ground {

// The longest text printable() returns by default: a log line of the console (an event text of
// 119 bytes, every byte escaped, with its prefix, fits).
inline constexpr std::size_t kMaxShownBytes = 1024;

// s with every byte that could move the cursor, change the terminal (ESC, CSI, OSC, BEL, ...),
// hide or reorder text, or is not valid UTF-8 written as \xHH: kept are printable ASCII
// (0x20..0x7E) and well-formed UTF-8 (no overlong forms, surrogates or code points above
// U+10FFFF) of code points that are neither C1 controls (U+0080..U+009F, 8-bit CSI among them),
// bidirectional controls (U+061C, U+200E, U+200F, U+202A..U+202E, U+2066..U+2069) nor line or
// paragraph separators (U+2028, U+2029). At most max_bytes long: a longer result is cut at a
// character (never inside a UTF-8 sequence or an escape) and ends with "...".
// Idempotent (what it returns, it returns unchanged), so that layers may each apply it.
std::string printable(std::string_view s, std::size_t max_bytes = kMaxShownBytes);

}  // namespace ground
