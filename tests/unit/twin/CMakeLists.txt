# `botlab twin`'s measures and truth track (sim/twin).
botlab_add_gtest(twin_unit_tests SOURCES twin_measures_test.cpp LIBS botlab_twin LABELS "unit;twin")
