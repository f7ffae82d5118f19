// The console's command signer (ground/console/signer.hpp): its sequence counter across a
// console restart, and a counter file that is hostile or worn out. The fsw's side of the same
// numbers is test_auth.cpp.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>

#include "console/signer.hpp"
#include "security/command_auth.hpp"
#include "support/temp_dir.hpp"

namespace fs = fsw::security;

namespace {

constexpr std::uint32_t kKeyId = 77;

class auth_signer : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(tmp_.ok());
    dir_ = tmp_.path();
    key_ = tmp_.file("command.key");
    std::ofstream(key_) << kKeyId << " " << std::string(64, 'a') << "\n";
    ::chmod(key_.c_str(), 0600);
  }
  std::string seq_file() const { return key_ + ".seq"; }
  void write_seq(const std::string& text) const { std::ofstream(seq_file(), std::ios::trunc) << text; }
  // Signs one command; its sequence number, or 0 if refused (*error says why).
  static std::uint64_t sign(ground::CommandSigner* s, std::string* error) {
    fsw::interfaces::Telecommand c{};
    formation_ground_Telecommand wire{};
    return s->sign(&c, &wire, error) ? c.auth_seq : 0;
  }
  static std::uint64_t now_us() {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count());
  }
  test_support::TempDir tmp_{"fsw-signer"};
  std::string dir_, key_;
};

}  // namespace

TEST_F(auth_signer, ARestartedConsoleContinuesAboveItsLastNumber) {
  std::string error;
  std::uint64_t last = 0;
  {
    ground::CommandSigner s;
    ASSERT_TRUE(s.open(key_, 0, "", &error)) << error;
    const std::uint64_t first = sign(&s, &error);
    last = sign(&s, &error);
    EXPECT_GT(last, first);
  }
  write_seq(std::to_string(kKeyId) + " " + std::to_string(last + 5'000'000'000ULL) + "\n");  // ahead of the clock
  ground::CommandSigner s;
  ASSERT_TRUE(s.open(key_, 0, "", &error)) << error;
  EXPECT_EQ(sign(&s, &error), last + 5'000'000'001ULL);
}

// "-5" used to be read as 2^64 - 5: the console then sent numbers that burn the key (the fsw
// refuses everything below the highest it accepted) and wrapped to the clock three commands
// later, refused as old for ever. A counter file the console never writes is refused at open.
TEST_F(auth_signer, ACounterFileTheConsoleNeverWritesIsRefused) {
  for (const std::string& bad : {std::to_string(kKeyId) + " -5\n", std::to_string(kKeyId) + " 99999999999999999999999\n",
                                 std::string("garbage\n"), std::string(""), std::to_string(kKeyId) + " 12 extra\n"}) {
    write_seq(bad);
    ground::CommandSigner s;
    std::string error;
    EXPECT_FALSE(s.open(key_, 0, "", &error)) << bad;
    EXPECT_NE(error.find("command counter " + seq_file()), std::string::npos) << bad << ": " << error;
  }
}

// The last number of a key: nothing more can be signed under it (the next would wrap below what
// the fsw has accepted); the console says to rotate the key instead of sending a dead command.
TEST_F(auth_signer, AnExhaustedKeyIsRefusedNotWrapped) {
  write_seq(std::to_string(kKeyId) + " 18446744073709551615\n");
  ground::CommandSigner s;
  std::string error;
  ASSERT_TRUE(s.open(key_, 0, "", &error)) << error;
  EXPECT_EQ(sign(&s, &error), 0u);
  EXPECT_NE(error.find("exhausted"), std::string::npos) << error;
}

// A counter of another key (the file was shared, or the key file replaced) is not this key's:
// the clock gives the next number.
TEST_F(auth_signer, AnotherKeysCounterStartsFromTheClock) {
  write_seq("5 18446744073709551000\n");
  ground::CommandSigner s;
  std::string error;
  ASSERT_TRUE(s.open(key_, 0, "", &error)) << error;
  const std::uint64_t before = now_us();
  const std::uint64_t n = sign(&s, &error);
  EXPECT_GE(n, before);
  EXPECT_LT(n, before + 60'000'000ULL);
}

// A temporary file left in place (or a symbolic link put there) is replaced, never written through.
TEST_F(auth_signer, TemporaryFileSymlinkIsNotFollowed) {
  const std::string victim = dir_ + "/victim";
  std::ofstream(victim) << "precious\n";
  ASSERT_EQ(::symlink(victim.c_str(), (seq_file() + ".tmp").c_str()), 0);
  ground::CommandSigner s;
  std::string error;
  ASSERT_TRUE(s.open(key_, 0, "", &error)) << error;
  ASSERT_NE(sign(&s, &error), 0u) << error;
  std::ifstream in(victim);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "precious\n");
}
