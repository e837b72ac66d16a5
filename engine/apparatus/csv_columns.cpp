#include "engine/apparatus/csv_columns.h"

#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace shearlab::engine {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}
}  // namespace

std::pair<std::vector<double>, std::vector<double>> read_two_column_csv(
    const std::string& path, const std::string& first, const std::string& second) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the CSV file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "", "empty CSV file");
  const auto comma = line.find(',');
  if (comma == std::string::npos || trim(line.substr(0, comma)) != first ||
      trim(line.substr(comma + 1)) != second)
    throw InputError(path, "line 1", "expected the header `" + first + "," + second + "`");
  std::vector<double> a, b;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    const auto c = line.find(',');
    try {
      if (c == std::string::npos) throw std::invalid_argument("no comma");
      std::size_t used = 0;
      const std::string x = trim(line.substr(0, c)), y = trim(line.substr(c + 1));
      a.push_back(std::stod(x, &used));
      if (used != x.size()) throw std::invalid_argument("trailing text");
      b.push_back(std::stod(y, &used));
      if (used != y.size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw InputError(path, "line " + std::to_string(number), "expected two numbers `x,y`");
    }
  }
  return {std::move(a), std::move(b)};
}

}  // namespace shearlab::engine

namespace shearlab::engine {

// Built by appending: GCC 12 warns (-Wrestrict, a false positive) on "[" + s + "]".
std::string index_suffix(std::size_t i) {
  std::string s(1, '[');
  s += std::to_string(i);
  s += ']';
  return s;
}

}  // namespace shearlab::engine
