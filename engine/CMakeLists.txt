# engine: particles, contacts, walls, cells, integrator, HDF5 output and checkpoints.
# Knows Eigen, HDF5 and OpenMP only (docs/architecture.md).
add_library(shearlab_engine STATIC
  cell.cpp
  walls.cpp
  neighbors.cpp
  gathered_sums.cpp
  huge_pages.cpp
  prefetch_choice.cpp
  forces.cpp
  integrator.cpp
  simulation.cpp
  attached_particles.cpp
  packing.cpp
  io/hdf5_file.cpp
  io/checkpoint.cpp
  io/particle_csv.cpp
  io/output_file.cpp
  io/output_folder.cpp
  io/xdmf.cpp
  particle_digest.cpp
  scene.cpp)
add_library(shearlab::engine ALIAS shearlab_engine)
target_include_directories(shearlab_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_engine PUBLIC shearlab::core Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE hdf5::hdf5)
shearlab_target_defaults(shearlab_engine)
# The batched force loop vectorises only if sqrt need not set errno and a select may
# evaluate both sides (neither changes a result). No FMA contraction: a build for a CPU
# with FMA then gives the same bits as the generic one.
target_compile_options(shearlab_engine PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
add_subdirectory(apparatus)
