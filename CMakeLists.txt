cmake_minimum_required(VERSION 3.22)
project(rotorhq VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROTORHQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTORHQ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROTORHQ_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ROTORHQ_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# rotorhq_require_links(VAR FLAGS SOURCE MESSAGE): fails the configure with MESSAGE unless SOURCE compiles
# and links with FLAGS, so that a missing compiler runtime shows here and not at the end of a long build.
# A failed result is not cached: after installing the missing package, configuring again re-checks.
include(CheckCXXSourceCompiles)
function(rotorhq_require_links var flags source message)
  if(NOT ${var})
    unset(${var} CACHE)
  endif()
  set(CMAKE_REQUIRED_FLAGS "${flags}")
  set(CMAKE_REQUIRED_LINK_OPTIONS "${flags}")
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_compiles("${source}" ${var})
  if(NOT ${var})
    message(FATAL_ERROR "${message}")
  endif()
endfunction()

if(ROTORHQ_SANITIZE)
  rotorhq_require_links(ROTORHQ_SANITIZERS_LINK "-fsanitize=address,undefined" "int main() { return 0; }"
    "ROTORHQ_SANITIZE=ON: ${CMAKE_CXX_COMPILER} cannot link a program with -fsanitize=address,undefined \
(gcc needs libasan8 and libubsan1, which build-essential brings; clang needs libclang-rt-14-dev)")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ROTORHQ_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROTORHQ_FUZZ=ON needs clang: configure with CC=clang CXX=clang++ (and libclang-rt-14-dev)")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(NLopt REQUIRED)
set(CURSES_NEED_WIDE TRUE)
find_package(Curses REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# MPI is optional: found, `rotorhq study` distributes its points over the ranks of mpirun (README
# "Trade studies"); not found (or ROTORHQ_WITH_MPI=OFF), studies use the threads of one machine.
option(ROTORHQ_WITH_MPI "Build rotorhq study's MPI distribution when MPI is found" ON)
if(ROTORHQ_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "rotorhq: MPI found (${MPI_CXX_LIBRARY_VERSION_STRING}): rotorhq study runs under mpirun")
  find_program(ROTORHQ_MPIEXEC NAMES mpirun mpiexec)
else()
  message(STATUS "rotorhq: MPI not used: rotorhq study runs on the threads of one machine")
endif()

# Specification data (ADS-33 boundaries) ship beside the binary and are also compiled in as a fallback.
set(ROTORHQ_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(core)
add_subdirectory(sessions)
add_subdirectory(ui)
add_subdirectory(src)
if(ROTORHQ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(ROTORHQ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ROTORHQ_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
