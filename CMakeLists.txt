cmake_minimum_required(VERSION 3.25)
project(korevo VERSION 0.1.0 LANGUAGES CXX)

# korevo: evolving vision-based line-following controllers for the KoreBot.
# The firmware core (firmware/core) builds for the host and for the XScale; the
# desktop side (desktop/, evolve/, tools/) only for the host.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(KOREVO_FUZZ "Build only the core and its libFuzzer targets (clang)" OFF)
option(KOREVO_WERROR "Warnings are errors in korevo's own code (the presets the test command builds)" OFF)
option(KOREVO_BENCH "Build the benchmarks (Google Benchmark; the sanitizer build leaves them out)" ON)
set(KOREVO_MAX_WIDTH 160 CACHE STRING "Widest camera image the interpreter's storage is sized for")
set(KOREVO_MAX_HEIGHT 120 CACHE STRING "Tallest camera image the interpreter's storage is sized for")
set(KOREVO_XSCALE_BUILD_DIR "" CACHE PATH
    "An XScale build of this tree; when set, host tests compare host results with it under qemu-arm")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # gcc 12 reports std::string concatenations as overlapping copies (a known
  # false positive, gcc bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${KOREVO_WERROR}>:-Werror>)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

enable_testing()

add_subdirectory(firmware)

if(KOREVO_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(hal)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(desktop)
  add_subdirectory(evolve)
  if(KOREVO_BENCH)
    add_subdirectory(bench)
  endif()
endif()
add_subdirectory(tools)
add_subdirectory(tests)
