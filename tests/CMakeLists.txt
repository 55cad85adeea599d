# Unit tests (GoogleTest through ctest). The core's tests build for both
# targets; in the XScale build ctest runs them under qemu-arm -cpu pxa255.
if(CMAKE_CROSSCOMPILING)
  # Debian ships GoogleTest's sources; build them with the cross compiler.
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  # Built with our warnings, but they are not its errors: -Werror is for korevo's own code.
  get_directory_property(_korevo_options COMPILE_OPTIONS)
  set(_gtest_options ${_korevo_options})
  list(FILTER _gtest_options EXCLUDE REGEX "Werror")
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${_gtest_options}")
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${_korevo_options}")
  set(KOREVO_GTEST_MAIN gtest_main)
else()
  find_package(GTest REQUIRED)
  set(KOREVO_GTEST_MAIN GTest::gtest_main)
endif()
include(GoogleTest)

# The tests' shared helpers (programs from text, test images, counting
# profiles), compiled once; it also holds the precompiled GoogleTest header
# that every test reuses (about 2.5 s a file saved, more under the sanitizers).
add_library(korevo_test_support STATIC core/test_support.cpp core/test_images.cpp)
target_link_libraries(korevo_test_support PUBLIC korevo_core ${KOREVO_GTEST_MAIN})
target_precompile_headers(korevo_test_support PRIVATE <gtest/gtest.h>)

function(korevo_tests_code_options name)
  # The code under test is built as it ships (-O3 on the host, -O1 under
  # the sanitizers); the tests' own code, GoogleTest's macros mostly, a
  # step lower (-O1, -O0), which halves its build and keeps its checks.
  if(CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
    target_compile_options(${name} PRIVATE -O1)
  elseif(CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_options(${name} PRIVATE -O0)
  endif()
endfunction()
korevo_tests_code_options(korevo_test_support)

function(korevo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE korevo_test_support)
  target_precompile_headers(${name} REUSE_FROM korevo_test_support)
  korevo_tests_code_options(${name})
  # Discovery at build time would run ARM binaries; list tests when ctest runs.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

# Core tests: both targets.
korevo_test(test_fixed core/test_fixed.cpp)
korevo_test(test_program_text core/test_program_text.cpp)
korevo_test(test_interpreter core/test_interpreter.cpp)
korevo_test(test_shared_subtrees core/test_shared_subtrees.cpp)
korevo_test(test_kernels_reference core/test_kernels_reference.cpp core/test_kernels_arithmetic.cpp)
korevo_test(test_no_allocation core/test_no_allocation.cpp
  support/counting_allocator.cpp)
target_link_libraries(test_no_allocation PRIVATE korevo_controller)
korevo_test(test_controller controller/test_controller.cpp)
target_link_libraries(test_controller PRIVATE korevo_controller)
korevo_test(test_v4l2_camera hal/test_v4l2_camera.cpp)
target_link_libraries(test_v4l2_camera PRIVATE korevo_hal_linux korevo_robot_run)
korevo_test(test_koremotor hal/test_koremotor.cpp)
target_link_libraries(test_koremotor PRIVATE korevo_hal_linux korevo_robot_run)
korevo_test(test_robot_run robot/test_robot_run.cpp support/counting_allocator.cpp)
target_link_libraries(test_robot_run PRIVATE korevo_robot_run)
target_compile_definitions(test_robot_run PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_hil_protocol hil/test_protocol.cpp)
target_link_libraries(test_hil_protocol PRIVATE korevo_hil_protocol)
korevo_test(test_hil_auth hil/test_message_auth.cpp)
target_link_libraries(test_hil_auth PRIVATE korevo_hil)
korevo_test(test_file_write files/test_file_write.cpp)
target_link_libraries(test_file_write PRIVATE korevo_files)
korevo_test(test_simulated_board controller/test_simulated_board.cpp)
target_link_libraries(test_simulated_board PRIVATE korevo_controller korevo_hal_sim)

if(CMAKE_CROSSCOMPILING)
  # The interpreter's ARM objects must not call libgcc's soft-float routines.
  add_test(NAME core_has_no_soft_float
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:korevo_core>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/core/check_no_soft_float.cmake)
  return()
endif()

# Host only: OpenCV oracles, the generator, the configuration and the commands.
korevo_test(test_kernels_opencv core/test_kernels_opencv.cpp)
target_link_libraries(test_kernels_opencv PRIVATE OpenCV::core OpenCV::imgproc)
korevo_test(test_generator evolve/test_generator.cpp)
target_link_libraries(test_generator PRIVATE korevo_evolve)
korevo_test(test_operators evolve/test_operators.cpp)
target_link_libraries(test_operators PRIVATE korevo_evolve)
korevo_test(test_evolver evolve/test_evolver.cpp)
target_link_libraries(test_evolver PRIVATE korevo_evolve)
target_compile_definitions(test_evolver PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_evolution_config evolve/test_evolution_config.cpp)
target_link_libraries(test_evolution_config PRIVATE korevo_evolve)
target_compile_definitions(test_evolution_config PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_world desktop/test_world.cpp desktop/test_world_file.cpp desktop/test_planar_camera.cpp)
target_compile_definitions(test_world PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_simulation desktop/test_simulation.cpp)
target_link_libraries(test_simulation PRIVATE korevo_desktop)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  # Its nearest-point definition runs Eigen over every piece of a line for
  # thousands of points: at -O0 that is ten times slower (and the -O0
  # precompiled header cannot serve an -O1 file).
  set_source_files_properties(desktop/test_simulation.cpp PROPERTIES COMPILE_OPTIONS -O1 SKIP_PRECOMPILE_HEADERS ON)
endif()
korevo_test(test_runs desktop/test_runs.cpp support/counting_allocator.cpp)
target_link_libraries(test_runs PRIVATE korevo_desktop korevo_controller)
target_compile_definitions(test_runs PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_camera_agreement desktop/test_camera_agreement.cpp)
target_link_libraries(test_camera_agreement PRIVATE korevo_desktop)
target_link_libraries(test_world PRIVATE korevo_desktop)
korevo_test(test_frame_comparison desktop/test_frame_comparison.cpp)
target_link_libraries(test_frame_comparison PRIVATE korevo_desktop OpenCV::core OpenCV::imgproc)
korevo_test(test_image_file desktop/test_image_file.cpp)
find_package(GIF 5 REQUIRED)
target_link_libraries(test_image_file PRIVATE korevo_desktop GIF::GIF)
korevo_test(test_bounded_input config/test_bounded_input.cpp)
target_link_libraries(test_bounded_input PRIVATE korevo_config korevo_eval korevo_desktop)
target_compile_definitions(test_bounded_input PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_config config/test_config.cpp)
target_link_libraries(test_config PRIVATE korevo_config)
target_compile_definitions(test_config PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

korevo_test(test_hil robot/test_hil.cpp)
target_link_libraries(test_hil PRIVATE korevo_robot_run korevo_desktop)
target_compile_definitions(test_hil PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_calibration robot/test_calibration.cpp)
target_link_libraries(test_calibration PRIVATE korevo_robot_run korevo_desktop)
target_compile_definitions(test_calibration PRIVATE KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
korevo_test(test_calibration_fit desktop/test_calibration_fit.cpp)
target_link_libraries(test_calibration_fit PRIVATE korevo_desktop)

add_executable(korevo-test-frames generators/test_frames.cpp core/test_images.cpp)
target_link_libraries(korevo-test-frames PRIVATE korevo_core)

# korevo eval and korevo-robot eval print the same text.
add_test(NAME eval_host_matches_robot_program
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/eval_agreement.sh
                 $<TARGET_FILE:korevo> $<TARGET_FILE:korevo-robot> "" $<TARGET_FILE:korevo-test-frames>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/eval-host)

add_executable(korevo-test-telemetry generators/test_telemetry.cpp)
target_link_libraries(korevo-test-telemetry PRIVATE korevo_controller)

# Calibration, HIL and replay with the host's robot program.
add_test(NAME calibration_hil_host
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/calibration.sh $<TARGET_FILE:korevo>
                 $<TARGET_FILE:korevo-robot> "" $<TARGET_FILE:korevo-test-telemetry> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/calibration-host)

# korevo simulate end to end.
add_test(NAME simulate_command
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/simulate.sh $<TARGET_FILE:korevo> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/simulate)

# Every end of every world range through assess, simulate and evolve.
add_test(NAME world_ranges
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/world_ranges.sh $<TARGET_FILE:korevo> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/world-ranges)

# korevo evolve end to end: threads, MPI (when built), kill and resume.
if(KOREVO_MPI)
  find_program(KOREVO_MPIRUN mpirun REQUIRED)
endif()
add_test(NAME evolve_command
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/evolve.sh $<TARGET_FILE:korevo> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/evolve "${KOREVO_MPIRUN}")
set_tests_properties(evolve_command PROPERTIES TIMEOUT 900)
# The README's main job as one command (scripts/evolve.sh), on the host
# preset's own build (the script builds and runs build/host), with the tiny
# configuration.
if(CMAKE_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build/host")
  set(_run ${CMAKE_CURRENT_BINARY_DIR}/evolve-script)
  add_test(NAME evolve_script
           COMMAND bash -c "rm -rf '${_run}' && exec bash '${PROJECT_SOURCE_DIR}/scripts/evolve.sh' \
--config tests/evolve/tiny.toml --generations 3 --out '${_run}' --workers 1 --assess-lines 3")
  set_tests_properties(evolve_script PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "wrote .*evolve-script: stats.csv, best.kvp")
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  # Under the sanitizers, what is checked is memory and arithmetic: the
  # repeats that show results do not depend on the thread count or the
  # speed levers are the optimised build's (they triple the run's time here).
  set_tests_properties(evolve_command PROPERTIES ENVIRONMENT KOREVO_SKIP_REPEATS=1)
  set_tests_properties(world_ranges PROPERTIES ENVIRONMENT KOREVO_SANITIZED=1)
endif()

# The twin: the same programs give the same outputs on the host and on the ARM
# build under qemu-arm (1000 random programs on several frames). Registered
# when the XScale build exists at configure time (scripts/test-all.sh builds
# it first).
if(KOREVO_XSCALE_BUILD_DIR AND EXISTS ${KOREVO_XSCALE_BUILD_DIR}/firmware/korevo-robot)
  find_program(KOREVO_QEMU_ARM qemu-arm REQUIRED)
  add_test(NAME eval_arm_matches_host
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/eval_agreement.sh
                   $<TARGET_FILE:korevo> ${KOREVO_XSCALE_BUILD_DIR}/firmware/korevo-robot "${KOREVO_QEMU_ARM} -cpu pxa255"
                   $<TARGET_FILE:korevo-test-frames> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/eval-arm)
  add_test(NAME twin_fidelity_1000_programs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/twin_fidelity.sh
                   $<TARGET_FILE:korevo> ${KOREVO_XSCALE_BUILD_DIR}/firmware/korevo-robot "${KOREVO_QEMU_ARM} -cpu pxa255"
                   $<TARGET_FILE:korevo-test-frames> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fidelity)
  set_tests_properties(twin_fidelity_1000_programs PROPERTIES TIMEOUT 1500)
  # Calibration and HIL with the ARM robot program under qemu.
  add_test(NAME calibration_hil_arm
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/calibration.sh $<TARGET_FILE:korevo>
                   ${KOREVO_XSCALE_BUILD_DIR}/firmware/korevo-robot "${KOREVO_QEMU_ARM} -cpu pxa255"
                   $<TARGET_FILE:korevo-test-telemetry> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/calibration-arm)
  set_tests_properties(calibration_hil_arm PROPERTIES TIMEOUT 900)
  # The committed cost profile follows the committed ARM code: the robot time
  # of every simulated run comes from it (scripts/estimate-profile.sh).
  add_test(NAME profile_matches_arm_code
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/profile_check.sh $<TARGET_FILE:korevo-estimate-profile>
                   ${KOREVO_XSCALE_BUILD_DIR}/tools/korevo-cost-harness ${KOREVO_QEMU_ARM} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/profile-check)
  # The system calls the robot program makes, each in docs/robot.md's table with the kernel it needs.
  add_test(NAME robot_syscalls_are_documented
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/robot_syscalls.sh $<TARGET_FILE:korevo>
                   ${KOREVO_XSCALE_BUILD_DIR}/firmware/korevo-robot ${KOREVO_QEMU_ARM} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/robot-syscalls)
  add_test(NAME deploy_local_then_run_under_qemu
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/deploy.sh ${PROJECT_SOURCE_DIR} ${KOREVO_XSCALE_BUILD_DIR}
                   "${KOREVO_QEMU_ARM} -cpu pxa255" ${CMAKE_CURRENT_BINARY_DIR}/deploy)
endif()

# The longest tests first, so that two cores stay busy to the end (ctest
# orders by COST when it has no timings of its own yet, as on a fresh clone).
set_tests_properties(evolve_command PROPERTIES COST 100)
set_tests_properties(world_ranges PROPERTIES COST 90)
set_tests_properties(eval_host_matches_robot_program calibration_hil_host PROPERTIES COST 40)
set_tests_properties(simulate_command PROPERTIES COST 15)
if(TEST calibration_hil_arm)
  set_tests_properties(calibration_hil_arm twin_fidelity_1000_programs PROPERTIES COST 40)
endif()

# The layers stay as documented, and the documentation's links resolve.
# These four check the repository's files, not a build: the optimised
# build runs them, the sanitizer build (Debug) would only repeat them.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_test(NAME structure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/structure.sh ${PROJECT_SOURCE_DIR})
  # docs/results.md is what the run folders give (scripts/results-page.sh).
  add_test(NAME results_page COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/results-page.sh --check)
  # docs/benchmarks.md is what docs/benchmarks/ gives (scripts/benchmarks-page.sh).
  add_test(NAME benchmarks_page COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/benchmarks-page.sh --check)
  # The sources in the project's style (.clang-format).
  add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
endif()
# README.md's example outputs are what the commands print.
add_test(NAME readme_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/commands/readme_examples.sh $<TARGET_FILE:korevo> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/readme-examples)
