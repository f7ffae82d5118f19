// Verifying a telecommand allocates nothing: neither operator new / malloc from the program's
// objects (fsw_count_allocations) nor any allocation inside OpenSSL's libcrypto, counted through
// CRYPTO_set_mem_functions (installed before OpenSSL's first allocation). The same counter sees
// the allocations of OpenSSL's one-shot HMAC(), so a zero is not vacuous.
#include <gtest/gtest.h>
#include <openssl/crypto.h>
#include <openssl/hmac.h>

#include <atomic>
#include <cstdlib>

#include "security/command_auth.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace fs = fsw::security;
using fsw::interfaces::RejectReason;

namespace {

std::atomic<std::size_t> g_openssl_allocs{0};
void* counting_malloc(std::size_t n, const char*, int) {
  g_openssl_allocs.fetch_add(1);
  return std::malloc(n);
}
void* counting_realloc(void* p, std::size_t n, const char*, int) {
  g_openssl_allocs.fetch_add(1);
  return std::realloc(p, n);
}
void counting_free(void* p, const char*, int) { std::free(p); }
const bool g_installed = CRYPTO_set_mem_functions(counting_malloc, counting_realloc, counting_free) == 1;

}  // namespace

TEST(auth_allocation, VerifyingAllocatesNothing) {
  ASSERT_TRUE(g_installed);
  static fs::CommandAuthenticator auth;  // keys loaded and state opened at initialisation
  fs::KeyEntry k{};
  k.key_id = 1;
  k.key.fill(0x5a);
  ASSERT_TRUE(auth.add_key(k));
  fs::HmacSha256 ground;
  ground.set_key(k.key.data(), k.key.size());
  fsw::interfaces::Telecommand c{};
  c.key_id = 1;
  c.auth_seq = 1;
  fs::Mac good{};
  fs::sign(ground, c, &good);
  fs::Mac bad = good;
  bad[0] ^= 0xff;
  char err[fs::kErrorMax];
  // A fresh state file for accept(); its (non-heap) writes are the file system calls.
  std::remove("/tmp/fsw-auth-allocation-state");
  ASSERT_TRUE(auth.open_state("/tmp/fsw-auth-allocation-state", true, err, sizeof err)) << err;
  std::size_t verdicts = 0;
  {
    fsw::test::AllocationScope scope;
    const std::size_t mallocs0 = fsw::test::malloc_call_count();
    const std::size_t ossl0 = g_openssl_allocs.load();
    for (int i = 0; i < 1000; ++i) {
      verdicts += auth.check(c, good.data()) == RejectReason::kNone ? 1u : 0u;
      verdicts += auth.check(c, bad.data()) == RejectReason::kBadMac ? 1u : 0u;
    }
    verdicts += auth.accept(c, good.data()) == RejectReason::kNone ? 1u : 0u;   // persists
    verdicts += auth.accept(c, good.data()) == RejectReason::kReplay ? 1u : 0u;
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
    EXPECT_EQ(g_openssl_allocs.load() - ossl0, 0u);
  }
  EXPECT_EQ(verdicts, 2002u);
  std::remove("/tmp/fsw-auth-allocation-state");
}

TEST(auth_allocation, CounterSeesOpenSslOneShotHmac) {
  ASSERT_TRUE(g_installed);
  const std::size_t ossl0 = g_openssl_allocs.load();
  const unsigned char key[32] = {1};
  const unsigned char msg[77] = {2};
  unsigned char out[32];
  unsigned len = 0;
  HMAC(EVP_sha256(), key, sizeof key, msg, sizeof msg, out, &len);
  EXPECT_EQ(len, 32u);
  EXPECT_GE(g_openssl_allocs.load() - ossl0, 1u) << "OpenSSL's HMAC() allocates a context per call";
}
