# The evolver: typed GP over the firmware core's interpreter, evaluated in
# the desktop twin; on threads, or on MPI ranks when Open MPI is installed.
find_package(MPI QUIET COMPONENTS CXX)
option(KOREVO_MPI "Build korevo evolve --mpi (Open MPI)" ${MPI_CXX_FOUND})
find_package(nlohmann_json 3 REQUIRED)
add_library(korevo_evolve STATIC src/generator.cpp src/operators.cpp src/breeding.cpp src/evolution_config.cpp
  src/evaluation.cpp src/evolver.cpp src/checkpoint.cpp src/mpi_evaluator.cpp)
target_include_directories(korevo_evolve PUBLIC include)
target_link_libraries(korevo_evolve PUBLIC korevo_core korevo_config korevo_desktop PRIVATE nlohmann_json::nlohmann_json)
if(KOREVO_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(korevo_evolve PRIVATE MPI::MPI_CXX)
  target_compile_definitions(korevo_evolve PUBLIC KOREVO_HAS_MPI=1)
else()
  target_compile_definitions(korevo_evolve PUBLIC KOREVO_HAS_MPI=0)
endif()
