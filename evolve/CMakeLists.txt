# The evolver: typed GP over the firmware core's interpreter.
add_library(korevo_evolve STATIC src/generator.cpp src/operators.cpp src/breeding.cpp src/evolution_config.cpp)
target_include_directories(korevo_evolve PUBLIC include)
target_link_libraries(korevo_evolve PUBLIC korevo_core korevo_config korevo_desktop)
