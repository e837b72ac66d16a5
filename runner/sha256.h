#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace shearlab::runner {

// SHA-256 (FIPS 180-4) as lowercase hex. Written here rather than linking a crypto
// library: job identity and artifact checksums need nothing more.
std::string sha256_hex(std::string_view data);

// SHA-256 of a file's bytes, read in blocks; throws RuntimeError if it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& file);

}  // namespace shearlab::runner
