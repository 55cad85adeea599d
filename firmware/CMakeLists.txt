# The firmware core: interpreter, image pipeline, kinematics. C++ standard
# library only; builds for the host and the XScale.
add_library(korevo_core STATIC
  core/src/interpreter.cpp
  # The image kernels by family; each family's AVX2 routes in a file of its
  # own, empty but on x86-64 (core/src/kernels/avx2.hpp).
  core/src/kernels/filters.cpp
  core/src/kernels/convolution.cpp
  core/src/kernels/arithmetic.cpp
  core/src/kernels/reductions.cpp
  core/src/kernels/median_avx2.cpp
  core/src/kernels/stdv_avx2.cpp
  core/src/kernels/convolution_avx2.cpp
  core/src/kernels/arithmetic_avx2.cpp
  core/src/kernels/reductions_avx2.cpp
  core/src/program.cpp
  core/src/program_text.cpp
  core/src/gray_file.cpp
  core/src/shared_subtrees.cpp
)
target_include_directories(korevo_core PUBLIC core/include)
target_compile_definitions(korevo_core PUBLIC
  KOREVO_MAX_WIDTH=${KOREVO_MAX_WIDTH} KOREVO_MAX_HEIGHT=${KOREVO_MAX_HEIGHT})

# The HIL protocol's codec (standard library only; fuzzed).
add_library(korevo_hil_protocol STATIC hil/src/protocol.cpp)
target_include_directories(korevo_hil_protocol PUBLIC hil/include)
target_link_libraries(korevo_hil_protocol PUBLIC korevo_core)

# Whole files: read with a bound on their size, written atomically (POSIX).
add_library(korevo_files STATIC files/src/file_read.cpp files/src/file_write.cpp files/src/core_files.cpp)
target_include_directories(korevo_files PUBLIC files/include)
target_link_libraries(korevo_files PUBLIC korevo_core)

# The configuration reader (robot description, cost profile) and program
# provenance, shared by the robot program and the desktop: toml++ from
# Debian, header-only, its implementation compiled once here.
find_path(KOREVO_TOMLPP_INCLUDE toml++/toml.h PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
if(CMAKE_CROSSCOMPILING)
  # Never put the host's /usr/include on the cross compiler's path: expose only
  # the toml++ folder, through a private include directory.
  set(_tomlpp_dir ${CMAKE_BINARY_DIR}/third-party-include)
  file(MAKE_DIRECTORY ${_tomlpp_dir})
  file(CREATE_LINK ${KOREVO_TOMLPP_INCLUDE}/toml++ ${_tomlpp_dir}/toml++ SYMBOLIC)
  set(KOREVO_TOMLPP_INCLUDE ${_tomlpp_dir})
endif()
add_library(korevo_config STATIC config/src/config.cpp config/src/provenance.cpp config/src/toml_implementation.cpp)
# toml++'s implementation stays a file of its own: in a unity batch a file
# before it would include toml++ without TOML_IMPLEMENTATION and leave it out.
set_source_files_properties(config/src/toml_implementation.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(korevo_config PUBLIC config/include)
target_include_directories(korevo_config SYSTEM PUBLIC ${KOREVO_TOMLPP_INCLUDE})
target_link_libraries(korevo_config PUBLIC korevo_core korevo_files)

if(KOREVO_FUZZ)  # the fuzz targets need the core, the HIL codec and the configuration reader
  return()
endif()

# The eval command's work, shared by `korevo eval` and `korevo-robot eval`.
add_library(korevo_eval STATIC eval/src/eval_session.cpp)
target_include_directories(korevo_eval PUBLIC eval/include)
target_link_libraries(korevo_eval PUBLIC korevo_core korevo_config)

# The controller loop shared by the robot and the simulation: core + HAL.
add_library(korevo_controller STATIC controller/src/controller.cpp)
target_include_directories(korevo_controller PUBLIC controller/include)
target_link_libraries(korevo_controller PUBLIC korevo_core korevo_hal)

# The robot program.
add_library(korevo_robot_run STATIC robot/robot_run.cpp robot/stop_signals.cpp robot/telemetry_file.cpp
  robot/calibration.cpp robot/hil_server.cpp)
target_include_directories(korevo_robot_run PUBLIC robot)
find_package(Threads REQUIRED)
target_link_libraries(korevo_robot_run PUBLIC korevo_controller korevo_config korevo_hal_linux korevo_calibration korevo_hil
  Threads::Threads)
add_executable(korevo-robot robot/main.cpp robot/command_args.cpp robot/eval_command.cpp robot/run_command.cpp
  robot/selftest_command.cpp robot/capture_command.cpp robot/calibrate_command.cpp robot/hil_command.cpp)
target_compile_definitions(korevo-robot PRIVATE KOREVO_VERSION="${PROJECT_VERSION}")
target_link_libraries(korevo-robot PRIVATE korevo_core korevo_config korevo_eval korevo_robot_run)

# Calibration's measurement plan and sample files, written on the robot and
# fitted on the desktop (standard library only); the HIL connection (POSIX
# sockets).
add_library(korevo_calibration STATIC calibration/src/plan.cpp calibration/src/samples.cpp)
target_include_directories(korevo_calibration PUBLIC calibration/include)
target_link_libraries(korevo_calibration PUBLIC korevo_core)
# The shared key that authenticates HIL messages: libsodium, Debian's. The
# robot links its armel static library, unpacked by scripts/install-deps.sh
# (no armel runtime is installed: the robot program is static).
if(CMAKE_CROSSCOMPILING)
  set(KOREVO_ARMEL_ROOT /opt/korevo/armel CACHE PATH
    "Debian armel packages unpacked for static linking (scripts/install-deps.sh)")
  find_library(KOREVO_SODIUM_LIBRARY NAMES libsodium.a PATHS ${KOREVO_ARMEL_ROOT}/usr/lib/arm-linux-gnueabi
    NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  find_path(KOREVO_SODIUM_INCLUDE sodium.h PATHS ${KOREVO_ARMEL_ROOT}/usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(NOT KOREVO_SODIUM_LIBRARY OR NOT KOREVO_SODIUM_INCLUDE)
    message(FATAL_ERROR "libsodium for armel not found under ${KOREVO_ARMEL_ROOT}: run scripts/install-deps.sh")
  endif()
  add_library(korevo_sodium STATIC IMPORTED)
  set_target_properties(korevo_sodium PROPERTIES IMPORTED_LOCATION ${KOREVO_SODIUM_LIBRARY})
  target_include_directories(korevo_sodium SYSTEM INTERFACE ${KOREVO_SODIUM_INCLUDE})
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
  add_library(korevo_sodium INTERFACE)
  target_link_libraries(korevo_sodium INTERFACE PkgConfig::SODIUM)
endif()
add_library(korevo_hil STATIC hil/src/connection.cpp hil/src/message_auth.cpp)
target_link_libraries(korevo_hil PUBLIC korevo_hil_protocol PRIVATE korevo_sodium)
