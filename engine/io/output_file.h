#pragma once
// One text output (summary.json, series.csv, final_particles.csv, an .xmf sidecar) written
// beside its final name and renamed onto it only once every byte is written: a full disk or
// a failed write leaves the earlier file whole and is an error naming the file, never a
// truncated file under the final name.
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace shearlab::engine::io {

class OutputFile {
 public:
  // Opens `path` + ".partial" for writing; throws RuntimeError naming `path` if it cannot.
  explicit OutputFile(std::filesystem::path path);
  // Removes the partial file of an output that was not committed (an exception on the way).
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::FILE* stream() { return file_; }
  void write(std::string_view text);
  // Flushes and closes the partial file, then renames it onto the final name; throws
  // RuntimeError naming the file (and removes the partial one) if any write failed.
  void commit();

 private:
  [[noreturn]] void fail(int error);
  std::filesystem::path path_;
  std::filesystem::path partial_;
  std::FILE* file_ = nullptr;
};

}  // namespace shearlab::engine::io
