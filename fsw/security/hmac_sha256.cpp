// SHA256_Init/Update/Final are deprecated as a public API in OpenSSL 3 but remain, and are the
// only interface that works on caller-owned contexts without allocating.
#define OPENSSL_SUPPRESS_DEPRECATED
#include "security/hmac_sha256.hpp"

#include <openssl/crypto.h>

namespace fsw::security {

bool HmacSha256::set_key(const std::uint8_t* key, std::size_t len) noexcept {
  constexpr std::size_t kBlock = 64;
  if (key == nullptr || len == 0 || len > kBlock) {
    return false;
  }
  std::array<std::uint8_t, kBlock> ipad{};
  std::array<std::uint8_t, kBlock> opad{};
  for (std::size_t i = 0; i < kBlock; ++i) {
    const std::uint8_t k = i < len ? key[i] : 0;
    ipad[i] = static_cast<std::uint8_t>(k ^ 0x36u);
    opad[i] = static_cast<std::uint8_t>(k ^ 0x5cu);
  }
  SHA256_Init(&inner_);
  SHA256_Update(&inner_, ipad.data(), ipad.size());
  SHA256_Init(&outer_);
  SHA256_Update(&outer_, opad.data(), opad.size());
  OPENSSL_cleanse(ipad.data(), ipad.size());
  OPENSSL_cleanse(opad.data(), opad.size());
  keyed_ = true;
  return true;
}

void HmacSha256::compute(const std::uint8_t* msg, std::size_t len, Mac* out) const noexcept {
  SHA256_CTX c = inner_;
  SHA256_Update(&c, msg, len);
  Mac inner_hash{};
  SHA256_Final(inner_hash.data(), &c);
  c = outer_;
  SHA256_Update(&c, inner_hash.data(), inner_hash.size());
  SHA256_Final(out->data(), &c);
  OPENSSL_cleanse(&c, sizeof c);
}

bool HmacSha256::verify(const std::uint8_t* msg, std::size_t len, const std::uint8_t* mac) const noexcept {
  if (!keyed_ || mac == nullptr) {
    return false;
  }
  Mac expected{};
  compute(msg, len, &expected);
  return CRYPTO_memcmp(expected.data(), mac, kMacSize) == 0;
}

void HmacSha256::clear() noexcept {
  OPENSSL_cleanse(&inner_, sizeof inner_);
  OPENSSL_cleanse(&outer_, sizeof outer_);
  keyed_ = false;
}

}  // namespace fsw::security
