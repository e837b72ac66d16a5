// The built binary's contract: help, version, exit codes and one-line errors.
#include <gtest/gtest.h>

#include <fstream>

#include "core/version.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using shearlab::test::run_shearlab;

TEST(Cli, help_lists_every_subcommand_and_exits_zero) {
  const auto r = run_shearlab("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* sub : {"campaign", "run", "status", "query", "export", "report", "sim", "bench",
                          "grains", "discrepancy", "version"}) {
    EXPECT_NE(r.output.find(sub), std::string::npos) << "missing subcommand " << sub;
  }
}

TEST(Cli, every_subcommand_has_help) {
  for (const char* sub : {"campaign", "campaign validate", "run", "status", "query", "export",
                          "report", "sim", "bench", "grains", "discrepancy", "version"}) {
    const auto r = run_shearlab(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, version_prints_revision_and_build_flags) {
  for (const char* args : {"version", "--version"}) {
    const auto r = run_shearlab(args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(std::string(shearlab::git_revision())), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("type="), std::string::npos) << r.output;
  }
}

TEST(Cli, validate_of_a_missing_file_exits_2_naming_the_file) {
  const auto r = run_shearlab("campaign validate missing.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.json"), std::string::npos) << r.output;
  // one line on stderr
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
}

TEST(Cli, validate_of_malformed_json_exits_2_naming_the_file) {
  shearlab::test::TempDir dir;
  const auto file = dir / "broken.json";
  std::ofstream(file) << "{ \"name\": ";
  const auto r = run_shearlab("campaign validate '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.json"), std::string::npos) << r.output;
}

TEST(Cli, unknown_subcommand_or_option_exits_2) {
  EXPECT_EQ(run_shearlab("no-such-command").exit_code, 2);
  EXPECT_EQ(run_shearlab("version --no-such-option").exit_code, 2);
  EXPECT_EQ(run_shearlab("").exit_code, 2);
}

TEST(Cli, run_refuses_a_non_finite_lease_and_a_max_jobs_below_one) {
  for (const char* args : {"run --lease-s nan", "run --lease-s inf", "run --lease-s 0.1",
                           "run --max-jobs 0", "run --max-jobs -5"}) {
    const auto r = run_shearlab(std::string("--db /nonexistent/x.db ") + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    const std::string option = std::string(args).substr(4, std::string(args).find(' ', 4) - 4);
    EXPECT_NE(r.output.find(option), std::string::npos) << args << ": " << r.output;
  }
}
