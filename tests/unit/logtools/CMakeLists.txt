botlab_add_gtest(logtools_tests
  SOURCES csv_export_test.cpp
  LIBS botlab_logtools
  LABELS "unit;logtools")

find_package(ZLIB REQUIRED)  # the tests write gzip files
botlab_add_gtest(carmen_tests
  SOURCES carmen_log_test.cpp timestamp_repair_test.cpp odometry_noise_test.cpp carmen_conversion_test.cpp
  LIBS botlab_logtools ZLIB::ZLIB
  LABELS "unit;logtools")
