# botlab/compat: the translation between BotLab's 2017 messages and the current MBot's, no LCM.
botlab_add_gtest(compat_unit_tests
  SOURCES translation_test.cpp echo_filter_test.cpp
  LIBS botlab_compat
  LABELS "unit;compat")
