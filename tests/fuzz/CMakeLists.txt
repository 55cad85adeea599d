# libFuzzer targets (preset `fuzz`, clang 14). ctest runs each for a bounded
# time from the seed corpus of example programs.
add_executable(fuzz_program_loader fuzz_program_loader.cpp)
target_link_libraries(fuzz_program_loader PRIVATE korevo_core)
target_link_options(fuzz_program_loader PRIVATE -fsanitize=fuzzer,address,undefined)

# Five targets, two at a time on two cores: three rounds of 16 s, so that the
# test command keeps its 10 minutes.
set(KOREVO_FUZZ_SECONDS 16 CACHE STRING "How long ctest runs each fuzz target")
set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz_program_loader
         COMMAND bash -c "mkdir -p '${corpus}' && cp '${PROJECT_SOURCE_DIR}'/examples/*.kvp '${PROJECT_SOURCE_DIR}'/tests/commands/programs/*.kvp '${corpus}/' && \
$<TARGET_FILE:fuzz_program_loader> -max_total_time=${KOREVO_FUZZ_SECONDS} -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${corpus}'")
set_tests_properties(fuzz_program_loader PROPERTIES TIMEOUT 600)

# The HIL protocol's decoder, seeded with one valid message of each type
# (written by the seed generator below).
add_executable(fuzz_hil_protocol fuzz_hil_protocol.cpp)
target_link_libraries(fuzz_hil_protocol PRIVATE korevo_hil_protocol)
target_link_options(fuzz_hil_protocol PRIVATE -fsanitize=fuzzer,address,undefined)
add_executable(hil_protocol_seeds hil_protocol_seeds.cpp)
target_link_libraries(hil_protocol_seeds PRIVATE korevo_hil_protocol)
set(hil_corpus ${CMAKE_CURRENT_BINARY_DIR}/hil-corpus)
add_test(NAME fuzz_hil_protocol
         COMMAND bash -c "mkdir -p '${hil_corpus}' && $<TARGET_FILE:hil_protocol_seeds> '${hil_corpus}' && \
$<TARGET_FILE:fuzz_hil_protocol> -max_total_time=${KOREVO_FUZZ_SECONDS} -max_len=70000 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${hil_corpus}'")
set_tests_properties(fuzz_hil_protocol PROPERTIES TIMEOUT 600)

# The configuration reader's two formats, seeded with the committed robot
# description, the profiles and the world files.
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE korevo_config)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
set(config_corpus ${CMAKE_CURRENT_BINARY_DIR}/config-corpus)
add_test(NAME fuzz_config
         COMMAND bash -c "mkdir -p '${config_corpus}' && cp '${PROJECT_SOURCE_DIR}'/configs/*.toml '${PROJECT_SOURCE_DIR}'/profiles/*.toml '${config_corpus}/' && \
$<TARGET_FILE:fuzz_config> -max_total_time=${KOREVO_FUZZ_SECONDS} -max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${config_corpus}'")
set_tests_properties(fuzz_config PROPERTIES TIMEOUT 600)

# Telemetry files, seeded with two rings as the robot writes them.
add_executable(fuzz_telemetry fuzz_telemetry.cpp)
# The telemetry format is header-only: its header and the core (korevo::Error).
target_include_directories(fuzz_telemetry PRIVATE ${PROJECT_SOURCE_DIR}/firmware/controller/include)
target_link_libraries(fuzz_telemetry PRIVATE korevo_core)
target_link_options(fuzz_telemetry PRIVATE -fsanitize=fuzzer,address,undefined)
add_executable(telemetry_seeds telemetry_seeds.cpp)
target_include_directories(telemetry_seeds PRIVATE ${PROJECT_SOURCE_DIR}/firmware/controller/include)
target_link_libraries(telemetry_seeds PRIVATE korevo_core)
set(telemetry_corpus ${CMAKE_CURRENT_BINARY_DIR}/telemetry-corpus)
add_test(NAME fuzz_telemetry
         COMMAND bash -c "mkdir -p '${telemetry_corpus}' && $<TARGET_FILE:telemetry_seeds> '${telemetry_corpus}' && \
$<TARGET_FILE:fuzz_telemetry> -max_total_time=${KOREVO_FUZZ_SECONDS} -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${telemetry_corpus}'")
set_tests_properties(fuzz_telemetry PROPERTIES TIMEOUT 600)

# World files: the reader, then the line of each scenario generated and
# indexed as every run does, seeded with the committed worlds. The desktop's
# world sources are compiled in here (the fuzz build has no desktop library).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_executable(fuzz_world fuzz_world.cpp ${PROJECT_SOURCE_DIR}/desktop/src/world_file.cpp
               ${PROJECT_SOURCE_DIR}/desktop/src/world.cpp ${PROJECT_SOURCE_DIR}/desktop/src/nurbs.cpp
               ${PROJECT_SOURCE_DIR}/desktop/src/line_index.cpp)
target_include_directories(fuzz_world PRIVATE ${PROJECT_SOURCE_DIR}/desktop/include ${PROJECT_SOURCE_DIR}/hal/include
                           ${PROJECT_SOURCE_DIR}/hal/sim/include ${PROJECT_SOURCE_DIR}/firmware/controller/include)
target_link_libraries(fuzz_world PRIVATE korevo_config Eigen3::Eigen)
target_link_options(fuzz_world PRIVATE -fsanitize=fuzzer,address,undefined)
set(world_corpus ${CMAKE_CURRENT_BINARY_DIR}/world-corpus)
add_test(NAME fuzz_world
         COMMAND bash -c "mkdir -p '${world_corpus}' && cp '${PROJECT_SOURCE_DIR}'/configs/worlds/*.toml '${world_corpus}/' && \
$<TARGET_FILE:fuzz_world> -max_total_time=${KOREVO_FUZZ_SECONDS} -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${world_corpus}'")
set_tests_properties(fuzz_world PROPERTIES TIMEOUT 600)
