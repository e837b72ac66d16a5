#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace shearlab::engine {

// Reads a two-column numeric CSV whose header names the columns exactly (e.g. `d_mm,passing`).
// Throws InputError naming the file and line on anything else.
std::pair<std::vector<double>, std::vector<double>> read_two_column_csv(
    const std::string& path, const std::string& first, const std::string& second);

// "[i]", the JSON-path suffix of an array element in error messages.
std::string index_suffix(std::size_t i);

}  // namespace shearlab::engine
