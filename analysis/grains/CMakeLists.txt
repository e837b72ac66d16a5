# grains: scanner image -> grains -> PSD and sphericity. The only target linking OpenCV.
add_library(shearlab_grains STATIC
  polygon.cpp
  subpixel_contour.cpp
  saturation_field.cpp
  watershed.cpp
  segmentation.cpp
  sphericity_correlation.cpp
  grain_analysis.cpp
  distributions.cpp
  scan_outputs.cpp
  gnuplot.cpp
  grains_commands.cpp
  grain_shapes_3d.cpp
  correlation_fit.cpp
  perimeter_check.cpp
  correlation_outputs.cpp
  synthetic_scan.cpp)
add_library(shearlab::grains ALIAS shearlab_grains)
target_include_directories(shearlab_grains PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_grains
  PUBLIC shearlab::core opencv_core opencv_imgproc
  PRIVATE opencv_imgcodecs nlohmann_json::nlohmann_json)
target_include_directories(shearlab_grains SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
shearlab_target_defaults(shearlab_grains)
