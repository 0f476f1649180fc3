# BotLab robot stack: firmware control core, host programs, simulator, tests.
cmake_minimum_required(VERSION 3.25)
project(botlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(BOTLAB_BUILD_TESTS "Build the ctest suite" ON)
option(BOTLAB_BUILD_BENCHMARKS "Build benchmark programs (Google Benchmark)" ON)

include(BotlabWarnings)   # one warnings policy for every target (BOTLAB_WERROR for CI)
include(BotlabSanitizers) # BOTLAB_SANITIZE=address,undefined for the debug preset

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm>=1.3)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2 REQUIRED)   # least squares: scan refinement, pose graph (Debian libceres-dev)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

if(BOTLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(BotlabTesting)
endif()

# Every part is required: a folder that is missing stops the configure step.
add_subdirectory(lcmtypes)
add_subdirectory(mbot_firmware)
add_subdirectory(botlab)
add_subdirectory(sim)
if(BOTLAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
