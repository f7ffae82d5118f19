// CrlWatch (fsw/io/dds/crl_watch.hpp), on a file written here with explicit mtimes (utimensat),
// and a clock given by the test: a change is reported at the first check a period after the
// last one, never before; a failed reload is reported again; an unchanged file never is.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "io/dds/crl_watch.hpp"

namespace fd = fsw::io::dds;

namespace {

constexpr std::int64_t kPeriod = 1000000000;

class crl_watch : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/fsw-crl-watch-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/crl.pem";
    std::ofstream(path_) << "placeholder, not a CRL\n";
    set_mtime(1000);
  }
  void TearDown() override {
    ::unlink(path_.c_str());
    ::rmdir(dir_.c_str());
  }
  void set_mtime(long sec, long nsec = 0) {
    const timespec t[2] = {{sec, nsec}, {sec, nsec}};
    ASSERT_EQ(::utimensat(AT_FDCWD, path_.c_str(), t, 0), 0);
  }
  std::string dir_, path_;
};

TEST_F(crl_watch, an_unchanged_file_is_never_reported) {
  fd::CrlWatch w(path_, kPeriod);
  w.loaded(0);
  for (std::int64_t t = 0; t <= 10 * kPeriod; t += kPeriod / 4) EXPECT_FALSE(w.changed(t)) << t;
}

TEST_F(crl_watch, a_change_is_reported_at_the_next_check_and_once) {
  fd::CrlWatch w(path_, kPeriod);
  w.loaded(0);
  set_mtime(1000, 1);  // one nanosecond later is a change
  EXPECT_FALSE(w.changed(kPeriod - 1));  // bounded rate: not before a period has passed
  EXPECT_TRUE(w.changed(kPeriod));
  w.loaded(kPeriod);  // the owner recreated its participant
  EXPECT_FALSE(w.changed(2 * kPeriod));
}

TEST_F(crl_watch, checks_are_a_period_apart_whatever_the_polling_rate) {
  fd::CrlWatch w(path_, kPeriod);
  w.loaded(0);
  EXPECT_FALSE(w.changed(kPeriod));  // a check: unchanged; the next one is at 2 periods
  set_mtime(2000);
  EXPECT_FALSE(w.changed(kPeriod + 1));
  EXPECT_FALSE(w.changed(2 * kPeriod - 1));
  EXPECT_TRUE(w.changed(2 * kPeriod));
}

TEST_F(crl_watch, a_failed_reload_is_reported_again_until_one_succeeds) {
  fd::CrlWatch w(path_, kPeriod);
  w.loaded(0);
  set_mtime(2000);
  ASSERT_TRUE(w.changed(kPeriod));
  w.loaded(kPeriod);  // recreation attempted (records the new mtime) ...
  w.reload_failed();  // ... and failed
  EXPECT_FALSE(w.changed(2 * kPeriod - 1));
  EXPECT_TRUE(w.changed(2 * kPeriod));
  w.loaded(2 * kPeriod);  // succeeded this time
  EXPECT_FALSE(w.changed(3 * kPeriod));
}

TEST_F(crl_watch, a_file_that_disappears_or_appears_is_a_change) {
  fd::CrlWatch w(path_, kPeriod);
  w.loaded(0);
  ASSERT_EQ(::unlink(path_.c_str()), 0);
  EXPECT_TRUE(w.changed(kPeriod));
  w.loaded(kPeriod);  // missing when loaded
  EXPECT_FALSE(w.changed(2 * kPeriod));
  std::ofstream(path_) << "placeholder\n";
  EXPECT_TRUE(w.changed(3 * kPeriod));
}

TEST(crl_watch_none, without_a_path_nothing_is_watched) {
  fd::CrlWatch w("", kPeriod);
  EXPECT_FALSE(w.enabled());
  w.loaded(0);
  EXPECT_FALSE(w.changed(100 * kPeriod));
}

}  // namespace
