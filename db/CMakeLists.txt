# db: the SQLite schema, migrations, the job queue's transitions, results, artifacts and
# fits (docs/database.md). Knows nothing of the engine or the runner.
add_library(shearlab_db STATIC
  database.cpp
  schema.cpp
  queue.cpp
  results.cpp)
add_library(shearlab::db ALIAS shearlab_db)
target_include_directories(shearlab_db PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_db PUBLIC shearlab::core SQLite::SQLite3)
shearlab_target_defaults(shearlab_db)
