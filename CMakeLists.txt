cmake_minimum_required(VERSION 3.25)
project(shearlab VERSION 0.4.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG" CACHE STRING "" FORCE)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SHEARLAB_NATIVE "Compile with -march=native" OFF)
option(SHEARLAB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SHEARLAB_WERROR "Treat warnings as errors (CI)" OFF)
option(SHEARLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SHEARLAB_BUILD_BENCH "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ShearlabOptions)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

include(ShearlabVersion)

add_subdirectory(core)
add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(runner)
add_subdirectory(analysis)
add_subdirectory(cli)

if(SHEARLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(SHEARLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# `cmake --build build --target format` rewrites the sources with the committed .clang-format.
find_program(CLANG_FORMAT_EXE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXE)
  file(GLOB_RECURSE SHEARLAB_FORMAT_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_SOURCE_DIR}/core/*.[ch]pp ${CMAKE_SOURCE_DIR}/core/*.h
    ${CMAKE_SOURCE_DIR}/engine/*.[ch]pp ${CMAKE_SOURCE_DIR}/engine/*.h
    ${CMAKE_SOURCE_DIR}/db/*.[ch]pp ${CMAKE_SOURCE_DIR}/db/*.h
    ${CMAKE_SOURCE_DIR}/runner/*.[ch]pp ${CMAKE_SOURCE_DIR}/runner/*.h
    ${CMAKE_SOURCE_DIR}/analysis/*.[ch]pp ${CMAKE_SOURCE_DIR}/analysis/*.h
    ${CMAKE_SOURCE_DIR}/cli/*.[ch]pp ${CMAKE_SOURCE_DIR}/cli/*.h
    ${CMAKE_SOURCE_DIR}/tests/*.[ch]pp ${CMAKE_SOURCE_DIR}/tests/*.h
    ${CMAKE_SOURCE_DIR}/bench/*.[ch]pp)
  add_custom_target(format COMMAND ${CLANG_FORMAT_EXE} -i ${SHEARLAB_FORMAT_SOURCES}
    COMMENT "clang-format on all sources")
endif()
