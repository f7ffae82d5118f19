#include "console/text.hpp"

#include <cstdint>

namespace ground {

namespace {

// The length of the well-formed UTF-8 sequence at s[i] (RFC 3629, Table 3-7 of Unicode), and its
// code point; 0 if the bytes there are not one.
std::size_t utf8_sequence(std::string_view s, std::size_t i, std::uint32_t* cp) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // no overlong form
    if (c == 0xED) hi = 0x9F;  // no surrogate
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;  // no overlong form
    if (c == 0xF4) hi = 0x8F;  // not above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size() || b(1) < lo || b(1) > hi) return 0;
  std::uint32_t v = c & (0xFFu >> (n + 1));
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    v = (v << 6) | (b(k) & 0x3Fu);
  }
  *cp = v;
  return n;
}

// Code points that control how text is shown rather than being shown.
bool hidden(std::uint32_t cp) {
  return (cp >= 0x80 && cp <= 0x9F) || cp == 0x061C || cp == 0x200E || cp == 0x200F || (cp >= 0x202A && cp <= 0x202E) ||
         (cp >= 0x2066 && cp <= 0x2069) || cp == 0x2028 || cp == 0x2029;
}

void escape(std::string* out, std::string_view bytes) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (const char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    out->append("\\x").push_back(kHex[c >> 4]);
    out->push_back(kHex[c & 0xF]);
  }
}

}  // namespace

std::string printable(std::string_view s, std::size_t max_bytes) {
  static constexpr std::string_view kCut = "...";
  const std::size_t room = max_bytes >= kCut.size() ? max_bytes - kCut.size() : 0;
  std::string out;
  std::size_t fits = 0;  // the length of out at the last character end within room
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 1;
    std::uint32_t cp = c;
    if (c >= 0x20 && c < 0x7F) {
      out.push_back(s[i]);
    } else if (c >= 0x80 && (n = utf8_sequence(s, i, &cp)) > 0 && !hidden(cp)) {
      out.append(s.substr(i, n));
    } else {
      if (n == 0) n = 1;  // a byte that starts no sequence: escaped alone
      escape(&out, s.substr(i, n));
    }
    i += n;
    if (out.size() > max_bytes) {
      out.resize(fits);
      if (max_bytes >= kCut.size()) out.append(kCut);
      return out;
    }
    if (out.size() <= room) fits = out.size();
  }
  return out;
}

}  // namespace ground
