botlab_add_gtest(logtools_tests
  SOURCES csv_export_test.cpp
  LIBS botlab_logtools
  LABELS unit)
