# The hardware abstraction: one small interface per device. Headers only, and
# they depend on nothing.
add_library(korevo_hal INTERFACE)
target_include_directories(korevo_hal INTERFACE include)

# The simulated board: the simulation as just another board. It talks to the
# simulated world through hal::SimulatedWorld, which desktop/ implements.
add_library(korevo_hal_sim STATIC sim/src/simulated_board.cpp)
target_include_directories(korevo_hal_sim PUBLIC sim/include)
target_link_libraries(korevo_hal_sim PUBLIC korevo_hal)
