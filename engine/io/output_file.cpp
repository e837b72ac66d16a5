#include "engine/io/output_file.h"

#include <cerrno>
#include <cstring>
#include <string>

#include "core/errors.h"

namespace shearlab::engine::io {

OutputFile::OutputFile(std::filesystem::path path) : path_(std::move(path)), partial_(path_.string() + ".partial") {
  file_ = std::fopen(partial_.c_str(), "w");
  if (!file_) throw RuntimeError("cannot write " + path_.string() + ": " + std::strerror(errno));
}

OutputFile::~OutputFile() {
  if (!file_) return;
  std::fclose(file_);
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
}

void OutputFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail(errno);
}

void OutputFile::fail(int error) {
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
  throw RuntimeError("cannot write " + path_.string() + ": " + std::strerror(error ? error : EIO));
}

void OutputFile::commit() {
  // A buffered write fails only when flushed: the error may first show in fflush or fclose.
  errno = 0;
  if (std::ferror(file_) || std::fflush(file_) != 0) fail(errno);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    const int error = errno;
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
    throw RuntimeError("cannot write " + path_.string() + ": " + std::strerror(error ? error : EIO));
  }
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(partial_, ec);
    throw RuntimeError("cannot move " + partial_.string() + " onto " + path_.string() + ": " + why);
  }
}

}  // namespace shearlab::engine::io
