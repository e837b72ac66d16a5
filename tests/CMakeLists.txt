# Tests mirror the source folders. Labels: unit (fast, in-process), integration (real
# files, processes, servers), slow (paper-scale; excluded from the default run).
#
# shearlab_add_test(NAME name LABELS unit|integration|slow SOURCES ... LIBS ...)
function(shearlab_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} shearlab_test_support GTest::gtest GTest::gmock GTest::gtest_main)
  shearlab_target_defaults(${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_library(shearlab_test_support STATIC support/run_command.cpp support/temp_dir.cpp)
target_include_directories(shearlab_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(shearlab_test_support PUBLIC
  SHEARLAB_BIN="$<TARGET_FILE:shearlab>"
  SHEARLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
shearlab_target_defaults(shearlab_test_support)
add_dependencies(shearlab_test_support shearlab)

add_subdirectory(cli)
add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(runner)
add_subdirectory(analysis)
add_subdirectory(grains)
