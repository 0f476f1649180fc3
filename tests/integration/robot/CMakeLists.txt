# `botlab robot` as a user runs it, with stand-ins for the robot's programs (fake_program.sh).
botlab_add_gtest(botlab_robot_cli_test SOURCES botlab_robot_cli_test.cpp
                 LIBS botlab_messages LABELS "integration;robot")
target_compile_definitions(botlab_robot_cli_test PRIVATE BOTLAB_EXE="$<TARGET_FILE:botlab>")
add_dependencies(botlab_robot_cli_test botlab)
