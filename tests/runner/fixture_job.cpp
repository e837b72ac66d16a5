// TEST FIXTURE, not a simulation: a tiny real job program with the command-line
// contract of `shearlab sim SPEC.json --out DIR` (docs/test-spec.md), used to test the
// queue mechanics and to benchmark them. It writes progress.json, a small test.h5
// (plain bytes, not HDF5) and summary.json derived from the spec.
//
// Behaviour is steered by the spec's test_id (so one campaign can mix behaviours) and by
// the environment:
//   test_id contains "bad-spec"     -> exits 2 (permanent failure)
//   test_id contains "always-crash" -> aborts (SIGABRT) on every attempt
//   test_id contains "crash-once"   -> exits 1 on its first attempt, then succeeds
//   FIXTURE_SLEEP_MS=N              -> sleeps N ms in the middle (with checkpoint.h5 written)
//   FIXTURE_RUN_LOG=FILE            -> appends "<test_id> <pid>" to FILE at start
// Every start appends a line to DIR/runs.log.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

void append_line(const fs::path& file, const std::string& line) {
  // O_APPEND: concurrent writers never interleave a short line.
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  const std::string text = line + "\n";
  [[maybe_unused]] auto n = ::write(fd, text.data(), text.size());
  ::close(fd);
}

void write_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  std::ofstream(tmp, std::ios::binary | std::ios::trunc) << text;
  fs::rename(tmp, file);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || std::string(argv[2]) != "--out") {
    std::fprintf(stderr, "usage: fixture_job SPEC.json --out DIR\n");
    return 2;
  }
  const fs::path out = argv[3];
  nlohmann::json spec;
  try {
    std::ifstream in(argv[1]);
    spec = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fixture_job: bad spec: %s\n", e.what());
    return 2;
  }
  const std::string id = spec.value("test_id", "");
  append_line(out / "runs.log", std::to_string(::getpid()));
  if (const char* log = std::getenv("FIXTURE_RUN_LOG"))
    append_line(log, id + " " + std::to_string(::getpid()));
  const bool resumed = fs::exists(out / "checkpoint.h5");

  if (id.find("bad-spec") != std::string::npos) {
    std::fprintf(stderr, "fixture_job: %s: shear.csr: not accepted by this fixture\n", argv[1]);
    return 2;
  }
  if (id.find("always-crash") != std::string::npos) std::abort();
  if (id.find("crash-once") != std::string::npos && !fs::exists(out / "crashed-once")) {
    std::ofstream(out / "crashed-once") << "1";
    std::fprintf(stderr, "fixture_job: simulated crash\n");
    return 1;
  }
  write_atomically(
      out / "progress.json",
      R"({"phase":"consolidation","gamma":0,"cycle":0,"fraction":0.1,"eta_s":1,"updated_unix":0})");
  if (const char* ms = std::getenv("FIXTURE_SLEEP_MS")) {
    write_atomically(out / "checkpoint.h5", "checkpoint of " + id);
    const int n = std::atoi(ms);
    for (int i = 0; i < 10; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(n / 10));
      write_atomically(out / "progress.json",
                       R"({"phase":"shear","gamma":)" + std::to_string(0.025 * i) +
                           R"(,"cycle":0,"fraction":)" + std::to_string(0.1 * (i + 1)) +
                           R"(,"eta_s":)" + std::to_string((10 - i) * n / 10000.0) + "}");
    }
  }
  // test.h5 stands in for the HDF5 file: a few kB determined by the spec.
  std::string payload;
  const std::string seed = spec.dump();
  for (int i = 0; i < 64; ++i) payload += seed.substr(0, 64) + std::to_string(i);
  write_atomically(out / "test.h5", payload);
  auto get = [&](const char* a, const char* b) -> nlohmann::json {
    if (spec.contains(a) && spec[a].contains(b)) return spec[a][b];
    return nullptr;
  };
  nlohmann::json summary = {
      {"test_id", id},
      {"protocol", spec.value("protocol", "")},
      {"spec_hash", "fixture"},
      {"engine_version", "fixture"},
      {"n_particles", 100},
      {"steps", 10},
      {"wall_time_s", 0.0},
      {"threads", 1},
      {"e0", get("specimen", "e0")},
      {"sigma_z0_kPa", get("consolidation", "sigma_z0_kPa")},
      {"csr", get("shear", "csr")},
      {"max_inertial_number", 1e-5},
      {"inertial_limit_exceeded", false},
      {"resumed", resumed},
      {"final",
       {{"gamma", 0.1},
        {"e", 0.7},
        {"tau_kPa", 50.0},
        {"sigma_z_kPa", 100.0},
        {"stress_ratio", 0.5},
        {"r_u", 0.0}}},
      {"peak", {{"stress_ratio", 0.6}, {"gamma", 0.05}}},
      {"critical",
       {{"reached", false}, {"stress_ratio", nullptr}, {"e", nullptr}, {"sigma_z_kPa", nullptr}}},
      {"n_liq",
       {{"gamma_da_7.5", nullptr},
        {"gamma_sa_3.75", nullptr},
        {"ru_0.95", nullptr},
        {"failure_line", nullptr}}}};
  write_atomically(out / "summary.json", summary.dump(2));
  write_atomically(out / "progress.json", R"({"phase":"done","fraction":1,"eta_s":0})");
  fs::remove(out / "checkpoint.h5");
  return 0;
}
