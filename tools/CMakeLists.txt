# The desktop command `korevo`, and tools that build or check the project.

# Runs a program under qemu-arm for instruction counting (tools/profile).
add_executable(korevo-cost-harness profile/cost_harness.cpp)
target_link_libraries(korevo-cost-harness PRIVATE korevo_core korevo_calibration)
if(CMAKE_CROSSCOMPILING)
  return()
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc)
add_executable(korevo korevo/main.cpp korevo/eval.cpp korevo/generate.cpp korevo/arena.cpp korevo/render.cpp
  korevo/simulate.cpp korevo/assess.cpp korevo/evolve.cpp korevo/evolve_output.cpp korevo/telemetry.cpp korevo/fit.cpp korevo/hil.cpp
  korevo/replay.cpp korevo/compare_frames.cpp korevo/plot.cpp korevo/command_support.cpp)
target_compile_definitions(korevo PRIVATE KOREVO_VERSION="${PROJECT_VERSION}")
# The commands parse options and print; their work is in the libraries, which
# stay optimised. CLI11 2.1 is header-only and costs 16 s a file to compile
# at -O3 -g, 8 s without optimisation: the command layer builds unoptimised,
# and as one file (a unity build), so that CLI11 is compiled once rather than
# sixteen times (in batches of six: 17 s of CPU against 8 s as one).
target_compile_options(korevo PRIVATE -O0)
set_target_properties(korevo PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(korevo PRIVATE korevo_core korevo_config korevo_eval korevo_desktop korevo_evolve korevo_controller CLI11::CLI11
  OpenCV::core OpenCV::imgproc)

add_library(korevo_xscale_model STATIC profile/xscale_model.cpp)
target_include_directories(korevo_xscale_model PUBLIC profile)
add_executable(korevo-estimate-profile profile/estimate_profile.cpp)
target_link_libraries(korevo-estimate-profile PRIVATE korevo_xscale_model korevo_core korevo_config korevo_calibration CLI11::CLI11)
# Its one test needs the ARM build's harness, which only the optimised
# build's tests have: the sanitizer build leaves it out of `all`.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_target_properties(korevo-estimate-profile PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
