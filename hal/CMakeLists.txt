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
target_link_libraries(korevo_hal_linux PUBLIC korevo_hal)
