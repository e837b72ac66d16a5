#pragma once
#include <filesystem>

namespace shearlab::test {

// A fresh directory under the system temp folder, removed with everything in it on
// destruction (unless SHEARLAB_KEEP_TEST_FILES is set, to look at what a test wrote).
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }

 private:
  std::filesystem::path path_;
};

}  // namespace shearlab::test
