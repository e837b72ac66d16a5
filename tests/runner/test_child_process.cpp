// Job command lines and child processes.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

#include "runner/child_process.h"
#include "runner/result_columns.h"
#include "tests/support/temp_dir.h"

using namespace shearlab::runner;

TEST(JobCommand, appends_spec_and_out_unless_placeholders_are_given) {
  EXPECT_EQ(job_argv({"/bin/shearlab", "sim"}, "/j/spec.json", "/j"),
            (std::vector<std::string>{"/bin/shearlab", "sim", "/j/spec.json", "--out", "/j"}));
  EXPECT_EQ(job_argv({"prog", "--in={spec}", "{out}/x"}, "s.json", "/o"),
            (std::vector<std::string>{"prog", "--in=s.json", "/o/x"}));
}

TEST(JobCommand, split_honours_quotes) {
  EXPECT_EQ(split_command("a 'b c' \"d e\"  f ''"),
            (std::vector<std::string>{"a", "b c", "d e", "f", ""}));
  EXPECT_TRUE(split_command("").empty());
}

TEST(ChildProcess, reports_exit_codes_and_signals_and_logs_output) {
  shearlab::test::TempDir dir;
  {
    ChildProcess c({"/bin/sh", "-c", "echo hello; exit 3"}, dir / "log", dir.path());
    std::optional<ExitStatus> s;
    while (!(s = c.wait_for(1.0))) {
    }
    EXPECT_TRUE(s->exited());
    EXPECT_EQ(s->code, 3);
  }
  std::ifstream in(dir / "log");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "hello");
  ChildProcess c({"/bin/sh", "-c", "sleep 30"}, dir / "log", dir.path());
  EXPECT_FALSE(c.wait_for(0.05));
  const auto s = c.stop(5.0);
  EXPECT_EQ(s.signal, SIGTERM);
  EXPECT_NE(s.text().find("signal"), std::string::npos);
}

TEST(ChildProcess, a_missing_program_exits_127) {
  shearlab::test::TempDir dir;
  ChildProcess c({"/no/such/program"}, dir / "log", dir.path());
  std::optional<ExitStatus> s;
  while (!(s = c.wait_for(1.0))) {
  }
  EXPECT_EQ(s->code, 127);
}

TEST(ResultColumns, names_are_unique_sql_identifiers) {
  std::set<std::string> names = {"job_hash", "test_id", "protocol", "spec", "summary", "recorded"};
  for (const auto& c : result_columns()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_EQ(
        c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_"),
        std::string::npos)
        << c.name;
  }
  EXPECT_TRUE(names.count("final_e") && names.count("n_liq_gamma_da_7_5") &&
              names.count("spec_shear_csr"));
}
