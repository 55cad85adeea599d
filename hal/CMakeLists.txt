# The hardware abstraction: one small interface per device. Headers only, and
# they depend on nothing.
add_library(korevo_hal INTERFACE)
target_include_directories(korevo_hal INTERFACE include)

# The simulated board: the simulation as just another board. It talks to the
# simulated world through hal::SimulatedWorld, which desktop/ implements.
add_library(korevo_hal_sim STATIC sim/src/simulated_board.cpp)
target_include_directories(korevo_hal_sim PUBLIC sim/include)
target_link_libraries(korevo_hal_sim PUBLIC korevo_hal)

# The robot's drivers: V4L2 camera, KoreMotors over i2c-dev, behind the
# system-call seam (hal::Syscalls) that the tests emulate devices at.
add_library(korevo_hal_linux STATIC linux/src/syscalls.cpp linux/src/v4l2_camera.cpp linux/src/koremotor.cpp)
target_include_directories(korevo_hal_linux PUBLIC linux/include)
target_link_libraries(korevo_hal_linux PUBLIC korevo_hal korevo_core)  # core: its Error type (header only)
# The libv4l2 back-end, on hosts that have the library (never in the static
# XScale build): built, not exercised by the tests (docs/robot.md).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND AND NOT CMAKE_CROSSCOMPILING)
  pkg_check_modules(LIBV4L2 QUIET IMPORTED_TARGET libv4l2)
endif()
option(KOREVO_LIBV4L2 "Build the libv4l2 camera back-end (korevo-robot --libv4l2)" ${LIBV4L2_FOUND})
if(KOREVO_LIBV4L2)
  target_sources(korevo_hal_linux PRIVATE linux/src/libv4l2_syscalls.cpp)
  target_link_libraries(korevo_hal_linux PRIVATE PkgConfig::LIBV4L2)
  target_compile_definitions(korevo_hal_linux PRIVATE KOREVO_HAS_LIBV4L2=1)
else()
  target_compile_definitions(korevo_hal_linux PRIVATE KOREVO_HAS_LIBV4L2=0)
endif()
