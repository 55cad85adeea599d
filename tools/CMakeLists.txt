# The desktop command `korevo`, and tools that build or check the project.
find_package(CLI11 CONFIG REQUIRED)
add_executable(korevo korevo/main.cpp korevo/eval.cpp korevo/generate.cpp)
target_compile_definitions(korevo PRIVATE KOREVO_VERSION="${PROJECT_VERSION}" KOREVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(korevo PRIVATE korevo_core korevo_config korevo_desktop korevo_evolve CLI11::CLI11)
