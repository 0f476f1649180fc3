# C++ bindings of the message definitions, generated at build time with the lcm-gen that
# matches the installed LCM headers (Debian's 1.3.1; see ../shared/notes/platform.md).
set(BOTLAB_LCM_TYPES
  pose_xyt_t odometry_t lidar_t mbot_encoder_t mbot_imu_t mbot_motor_command_t
  occupancy_grid_t particle_t particles_t robot_path_t exploration_status_t
  timestamp_t reset_odometry_t message_received_t
  mbot_firmware_status_t)

set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/include")
set(generated_headers "")
foreach(type IN LISTS BOTLAB_LCM_TYPES)
  set(header "${gen_dir}/lcmtypes/${type}.hpp")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${LCM_GEN}" --cpp --cpp-std c++11 --cpp-hpath "${gen_dir}"
            "${CMAKE_CURRENT_SOURCE_DIR}/${type}.lcm"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${type}.lcm"
    COMMENT "lcm-gen ${type}.lcm"
    VERBATIM)
  list(APPEND generated_headers "${header}")
endforeach()

# The current (Pico-era) MBot's message set, package mbot_lcm_msgs (mbot_lcm_msgs/README.md):
# the same fields as its definitions, so the same fingerprints; generated the same way.
set(BOTLAB_MBOT_LCM_TYPES
  timestamp_t pose2D_t pose3D_t point3D_t twist2D_t twist3D_t
  mbot_encoders_t mbot_imu_t mbot_analog_t mbot_motor_pwm_t mbot_motor_vel_t
  mbot_message_received_t mbot_slam_reset_t slam_status_t lidar_t occupancy_grid_t
  particle_t particles_t path2D_t planner_request_t exploration_status_t joy_t
  mbot_apriltag_t mbot_apriltag_array_t mbot_cone_t mbot_cone_array_t)
foreach(type IN LISTS BOTLAB_MBOT_LCM_TYPES)
  set(header "${gen_dir}/mbot_lcm_msgs/${type}.hpp")
  set(source "${CMAKE_CURRENT_SOURCE_DIR}/mbot_lcm_msgs/${type}.lcm")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${LCM_GEN}" --cpp --cpp-std c++11 --cpp-hpath "${gen_dir}" "${source}"
    DEPENDS "${source}"
    COMMENT "lcm-gen mbot_lcm_msgs/${type}.lcm"
    VERBATIM)
  list(APPEND generated_headers "${header}")
endforeach()

add_custom_target(botlab_lcmtypes_gen DEPENDS ${generated_headers})
add_library(botlab_lcmtypes INTERFACE)
add_dependencies(botlab_lcmtypes botlab_lcmtypes_gen)
# SYSTEM: generated code is not ours to warn about.
target_include_directories(botlab_lcmtypes SYSTEM INTERFACE "${gen_dir}")
target_link_libraries(botlab_lcmtypes INTERFACE PkgConfig::LCM)
# LCM 1.3.1's generated decode stores floats and doubles through int32_t / int64_t pointers
# (lcm_coretypes.h), which breaks C++'s strict-aliasing rule: at -O3 GCC read a value-initialised
# message's floats back as 0 after a decode in the same function (found by `botlab twin`'s
# ODOMETRY). Every target that includes the generated headers is compiled without the
# strict-aliasing assumption; the algorithm libraries, which know nothing of LCM, keep it.
target_compile_options(botlab_lcmtypes INTERFACE -fno-strict-aliasing)
