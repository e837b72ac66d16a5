# Tests of db/ (see tests/CMakeLists.txt for shearlab_add_test).
shearlab_add_test(NAME db_queue LABELS unit
  SOURCES test_queue.cpp
  LIBS shearlab::db SQLite::SQLite3)
