// CrlWatch (fsw/io/dds/crl_watch.hpp) is called by the fsw's bridge thread once a period for as
// long as it runs: after construction it makes no heap allocation, neither operator new nor a
// malloc call from the program's objects (fsw_count_allocations), whether the CRL file is
// unchanged, changes (the owner then reloads), cannot be read, or a reload fails. The counter
// sees the one allocation the constructor makes (the copied path), so a zero is not vacuous.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "io/dds/crl_watch.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace fd = fsw::io::dds;

namespace {

constexpr std::int64_t kPeriod = 1000000000;

void set_mtime(const std::string& path, long sec) {
  const timespec t[2] = {{sec, 0}, {sec, 0}};
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), t, 0), 0);
}

class crl_watch_allocation : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/fsw-crl-watch-allocation-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    // Longer than any small-string buffer: copying it allocates.
    path_ = dir_ + "/a-certificate-revocation-list-with-a-long-name.pem";
    std::ofstream(path_) << "placeholder, not a CRL\n";
    set_mtime(path_, 1000);
  }
  void TearDown() override {
    ::unlink(path_.c_str());
    ::rmdir(dir_.c_str());
  }
  std::string dir_, path_;
};

TEST_F(crl_watch_allocation, the_constructor_allocation_is_counted) {
  fsw::test::AllocationScope scope;
  const fd::CrlWatch w(path_, kPeriod);
  EXPECT_TRUE(w.enabled());
  EXPECT_GE(scope.allocations(), 1u);
}

TEST_F(crl_watch_allocation, periodic_checks_allocate_nothing_unchanged_changed_or_missing) {
  fd::CrlWatch w(path_, kPeriod);
  int reported = 0;
  std::int64_t t = 0;
  fsw::test::AllocationScope scope;
  const std::size_t mallocs0 = fsw::test::malloc_call_count();
  w.loaded(t);
  // Unchanged: polled four times a period (the bridge thread polls much more often).
  for (int i = 0; i < 400; ++i) reported += w.changed(t += kPeriod / 4) ? 1 : 0;
  EXPECT_EQ(reported, 0);
  // Changed 100 times, each reported once and reloaded by the owner.
  for (long k = 1; k <= 100; ++k) {
    set_mtime(path_, 1000 + k);
    t += kPeriod;
    if (w.changed(t)) {
      ++reported;
      w.loaded(t);
    }
  }
  EXPECT_EQ(reported, 100);
  // A failed reload is reported again at the next check.
  set_mtime(path_, 5000);
  t += kPeriod;
  reported += w.changed(t) ? 1 : 0;
  w.reload_failed();
  t += kPeriod;
  reported += w.changed(t) ? 1 : 0;
  w.loaded(t);
  EXPECT_EQ(reported, 102);
  // The file removed (mid-rewrite): a change, the owner reloads; still nothing allocated.
  ::unlink(path_.c_str());
  t += kPeriod;
  reported += w.changed(t) ? 1 : 0;
  w.loaded(t);
  reported += w.changed(t += kPeriod) ? 1 : 0;
  EXPECT_EQ(reported, 103);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
}

}  // namespace
