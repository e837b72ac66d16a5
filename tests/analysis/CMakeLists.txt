# Tests of analysis/ (see tests/CMakeLists.txt for shearlab_add_test).

# Writes synthetic job folders (summary.json + test.h5) to the contract of docs/test-spec.md.
add_library(analysis_job_fixture STATIC job_fixture.cpp)
target_include_directories(analysis_job_fixture PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(analysis_job_fixture SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(analysis_job_fixture PUBLIC nlohmann_json::nlohmann_json
  PRIVATE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
shearlab_target_defaults(analysis_job_fixture)

shearlab_add_test(NAME analysis_fits_test LABELS unit
  SOURCES test_critical_state.cpp test_fits.cpp test_liquefaction.cpp test_micromechanics.cpp
    test_figure.cpp test_campaign_analysis.cpp
  LIBS shearlab::analysis)

shearlab_add_test(NAME analysis_series_reader_test LABELS integration
  SOURCES test_series_reader.cpp
  LIBS shearlab::analysis analysis_job_fixture)

shearlab_add_test(NAME analysis_report_test LABELS integration
  SOURCES test_report.cpp
  LIBS analysis_job_fixture nlohmann_json::nlohmann_json)

# Not a test: writes the synthetic campaign to a folder, for looking at a report by hand.
add_executable(analysis_write_synthetic_campaign write_synthetic_campaign.cpp)
target_link_libraries(analysis_write_synthetic_campaign PRIVATE analysis_job_fixture)
shearlab_target_defaults(analysis_write_synthetic_campaign)
