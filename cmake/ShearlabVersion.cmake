# The git revision and the build flags, baked into core/version so that every result
# records which engine made it.
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE SHEARLAB_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR SHEARLAB_GIT_REVISION STREQUAL "")
  set(SHEARLAB_GIT_REVISION "unknown")
endif()
set(SHEARLAB_BUILD_FLAGS
  "type=${CMAKE_BUILD_TYPE} cxx=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION} native=${SHEARLAB_NATIVE} sanitize=${SHEARLAB_SANITIZE} openmp=${OpenMP_CXX_VERSION}")
