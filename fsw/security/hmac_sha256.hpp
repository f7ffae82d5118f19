// HMAC-SHA-256 (RFC 2104 / FIPS 198-1) with the keyed inner and outer SHA-256 states computed
// once, when the key is loaded, so that a MAC costs two SHA-256 finishes on contexts copied to
// the stack: no heap (OpenSSL's one-shot HMAC() and EVP_MAC allocate a context per call), no
// locks, a bounded amount of work for a bounded message.
#pragma once

#include <openssl/sha.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace fsw::security {

inline constexpr std::size_t kMacSize = 32;   // SHA-256 output
inline constexpr std::size_t kKeySize = 32;   // the keys make-credentials writes
using Mac = std::array<std::uint8_t, kMacSize>;

class HmacSha256 {
 public:
  HmacSha256() = default;
  // Keys up to one SHA-256 block (64 bytes); returns false for an empty or longer key.
  bool set_key(const std::uint8_t* key, std::size_t len) noexcept;
  bool has_key() const noexcept { return keyed_; }
  // The MAC of msg[0..len). Allocation-free.
  void compute(const std::uint8_t* msg, std::size_t len, Mac* out) const noexcept;
  // Constant-time comparison of the MAC of msg with mac (CRYPTO_memcmp).
  bool verify(const std::uint8_t* msg, std::size_t len, const std::uint8_t* mac) const noexcept;
  // Overwrites the keyed states.
  void clear() noexcept;

 private:
  SHA256_CTX inner_{};  // SHA-256 state after (key ^ ipad)
  SHA256_CTX outer_{};  // SHA-256 state after (key ^ opad)
  bool keyed_ = false;
};

}  // namespace fsw::security
