# cli: the composition root. The `shearlab` executable wires the libraries' entry
# points to subcommands; each subcommand lives in its own cmd_*.cpp.
add_executable(shearlab
  main.cpp
  cmd_version.cpp
  cmd_campaign.cpp
  cmd_queue.cpp
  cmd_sim.cpp
  out_dir.cpp
  scene_json.cpp
  sim_test.cpp
  cmd_bench.cpp
  cmd_report.cpp
  cmd_grains.cpp
  cmd_discrepancy.cpp)
target_link_libraries(shearlab PRIVATE
  shearlab::core shearlab::engine shearlab::apparatus shearlab::db shearlab::runner shearlab::analysis
  shearlab::grains CLI11::CLI11 nlohmann_json::nlohmann_json)
shearlab_target_defaults(shearlab)
