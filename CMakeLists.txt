cmake_minimum_required(VERSION 3.25)
project(pmc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Progressive, lossless archival of polygon meshes")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PMC_WERROR "Treat warnings as errors" OFF)
option(PMC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PMC_FUZZ "Build only the codec, the mesh files and their libFuzzer targets (needs clang)"
       OFF)

include(GNUInstallDirs)

# --- Flags live on INTERFACE targets, never globally -------------------------------------
add_library(pmc_warnings INTERFACE)
target_compile_options(pmc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough
  $<$<BOOL:${PMC_WERROR}>:-Werror>)

add_library(pmc_sanitize INTERFACE)
if(PMC_SANITIZE)
  target_compile_options(pmc_sanitize INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(pmc_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# pmc_strict_fp (the codec's floating-point rule) is defined in codec/CMakeLists.txt, which the
# viewer's WebAssembly build (cli/viewer/wasm) includes too.

# The fuzz build (deploy/run-fuzzers.sh): the libraries that take hostile bytes, instrumented for
# libFuzzer's coverage and built with ASan and UBSan, and the targets in tests/fuzz. Nothing
# else, so it needs none of the other dependencies.
if(PMC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PMC_FUZZ needs clang (libFuzzer is clang's): CXX=clang++ cmake ...")
  endif()
  target_compile_options(pmc_sanitize INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  target_link_options(pmc_sanitize INTERFACE -fsanitize=address,undefined)
  add_subdirectory(codec)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)  # libpq: the catalog's second backend
find_package(spdlog REQUIRED)
find_package(draco REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Beast and Asio, for pmc serve
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

add_subdirectory(codec)
add_subdirectory(parallel)
add_subdirectory(storage)
add_subdirectory(daemon)
add_subdirectory(cli)
add_subdirectory(deploy)

if(PMC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
