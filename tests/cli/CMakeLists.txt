shearlab_add_test(NAME test_cli LABELS integration SOURCES test_cli.cpp LIBS shearlab::core)
