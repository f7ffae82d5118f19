// A fresh directory under /tmp for one test, removed with everything in it at the end.
#pragma once

#include <cstdlib>
#include <string>

namespace test_support {

class TempDir {
 public:
  explicit TempDir(const char* prefix = "fsw-test") {
    std::string t = std::string("/tmp/") + prefix + "-XXXXXX";
    path_ = ::mkdtemp(t.data()) != nullptr ? t : std::string();
  }
  ~TempDir() {
    if (!path_.empty()) (void)std::system(("rm -rf '" + path_ + "'").c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  bool ok() const { return !path_.empty(); }
  const std::string& path() const { return path_; }
  std::string file(const char* name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace test_support
