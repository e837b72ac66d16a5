// Writes the synthetic paper-like campaign of the report test into a folder, one job
// folder per test (summary.json + test.h5, engine_version "synthetic-test-fixture"), so
// that `shearlab report --from-dirs DIR/*` can be shown before any real run exists.
#include <iostream>

#include "tests/analysis/job_fixture.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " DIR\n";
    return 2;
  }
  for (const auto& d : shearlab::test::write_paper_like_campaign(argv[1]))
    std::cout << d.string() << '\n';
  return 0;
}
