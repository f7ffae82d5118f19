// Small files that must survive a crash or a power cut whole: the fsw's anti-replay state and
// the console's command counter (docs/ground.md "Security"). Initialisation and the bridge
// thread only (file system calls; no allocation).
#pragma once

#include <sys/stat.h>

#include <cstddef>
#include <cstdint>

namespace fsw::security {

inline constexpr std::size_t kDurablePathMax = 1024;

// Replaces path's content with data[0..len): a temporary file path.tmp (a stale one, or anything
// put in its place such as a symbolic link, is removed first, never written through), written,
// fsynced, renamed over path, and path's directory fsynced. True only if every step succeeded:
// false means the new content may not survive a power cut (path is then the old or the new
// content, never a mixture).
bool replace_file_durably(const char* path, const char* data, std::size_t len) noexcept;

enum class ReadResult { kOk, kCannotOpen, kNotRegular, kTooBig, kReadError };

// Reads a whole small regular file into buf (NUL-terminated; *len its length, *st its status).
// Never blocks on a FIFO. follow_links false: a symbolic link is kNotRegular. errno is the
// open's for kCannotOpen.
ReadResult read_small_file(const char* path, bool follow_links, char* buf, std::size_t cap, std::size_t* len,
                           struct stat* st) noexcept;

// A decimal number 0..max at *p (digits only: no sign, no blank), *p advanced past it. The
// number fields of these small text files (key ids, sequence numbers).
bool parse_decimal(const char** p, std::uint64_t max, std::uint64_t* out) noexcept;

// The reason for one of the failures above, for a message ("missing", "not a regular file", ...).
const char* read_result_text(ReadResult r, int open_errno) noexcept;

}  // namespace fsw::security
