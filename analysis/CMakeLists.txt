# analysis: fits, liquefaction, micromechanics, report. The OpenCV image analysis is
# its own target (grains/) so that nothing else links OpenCV.
add_library(shearlab_analysis STATIC
  least_squares.cpp
  critical_state.cpp
  failure_line.cpp
  paper_values.cpp
  liquefaction.cpp
  csr_n.cpp
  series_reader.cpp
  test_record.cpp
  micromechanics.cpp
  measurement.h
  campaign_analysis.cpp
  fit_rows.cpp
  figure.cpp
  report_figures.cpp
  report.cpp)
add_library(shearlab::analysis ALIAS shearlab_analysis)
target_include_directories(shearlab_analysis PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(shearlab_analysis SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(shearlab_analysis
  PUBLIC shearlab::core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
shearlab_target_defaults(shearlab_analysis)

add_subdirectory(grains)
