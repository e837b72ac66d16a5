#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/io/test_record.h"
#include "engine/measure/liquefaction.h"
#include "engine/simulation.h"

namespace shearlab::engine {

// What a test run saves to resume: the engine's whole state (engine/io/checkpoint.h)
// plus the controller's state (opaque bytes of plain numbers), the series and snapshots
// so far and the liquefaction tracker. Written to a temporary name and renamed.
struct RunCheckpointView {
  const std::string& spec_hash;
  const Simulation& sim;
  std::span<const char> state;
  const std::vector<SeriesRow>& rows;
  const std::vector<Snapshot>& snapshots;
  LiquefactionTracker::State tracker;
};

struct RunCheckpoint {
  std::string spec_hash;
  std::unique_ptr<Simulation> sim;
  std::vector<char> state;
  std::vector<SeriesRow> rows;
  std::vector<Snapshot> snapshots;
  LiquefactionTracker::State tracker{};
};

void write_run_checkpoint(const std::filesystem::path& path, const RunCheckpointView& c);
RunCheckpoint read_run_checkpoint(const std::filesystem::path& path);

}  // namespace shearlab::engine
