cmake_minimum_required(VERSION 3.25)
project(granstudy VERSION 0.1.0 LANGUAGES CXX)

# Optimized build unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANSTUDY_NATIVE "Compile for this CPU only (-march=native)" OFF)
option(GRANSTUDY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANSTUDY_BUILD_BENCH "Build the benchmark executable" ON)

# Sanitizer builds (scripts/sanitize.sh): "address" = AddressSanitizer +
# UndefinedBehaviorSanitizer, "thread" = ThreadSanitizer; every target of ours.
set(GRANSTUDY_SANITIZE "" CACHE STRING "Sanitizer build: address (ASan + UBSan), thread (TSan), fuzzer (libFuzzer, clang), or empty")
if(GRANSTUDY_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(GRANSTUDY_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(GRANSTUDY_SANITIZE STREQUAL "fuzzer")
  # libFuzzer (clang): everything instrumented for coverage, ASan and UBSan;
  # tests/fuzz/ links its targets with -fsanitize=fuzzer (scripts/fuzz.sh).
  set(GRANSTUDY_FUZZ ON)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
    -Wno-pass-failed)  # (clang notes every `omp simd` loop it leaves scalar under the sanitizers)
  add_link_options(-fsanitize=address,undefined)
elseif(NOT GRANSTUDY_SANITIZE STREQUAL "")
  message(FATAL_ERROR "GRANSTUDY_SANITIZE=${GRANSTUDY_SANITIZE}: expected address, thread, fuzzer or empty")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings and options as INTERFACE targets, linked by every target of ours.
add_library(granstudy_warnings INTERFACE)
target_compile_options(granstudy_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null)
add_library(granstudy::warnings ALIAS granstudy_warnings)

add_library(granstudy_options INTERFACE)
# Bit-identical results need IEEE semantics: no -ffast-math, no FMA contraction
# that would differ between call sites.
# -fopenmp-simd enables `#pragma omp simd` only (no OpenMP runtime, no threads).
# -fno-math-errno only drops the errno bookkeeping around sqrt (no change to
# any result) and lets sqrt be a single instruction.
target_compile_options(granstudy_options INTERFACE -ffp-contract=off -fno-math-errno -fopenmp-simd)
if(GRANSTUDY_NATIVE)
  target_compile_options(granstudy_options INTERFACE -march=native)
endif()
add_library(granstudy::options ALIAS granstudy_options)

# Version and git revision, recorded with every result.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE GRANSTUDY_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANSTUDY_GIT_REV)
  set(GRANSTUDY_GIT_REV "unknown")
endif()

# Executables land in build/ itself: build/granstudy, build/granstudy-bench.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(engine)
add_subdirectory(common)
add_subdirectory(study)
add_subdirectory(db)
add_subdirectory(runner)
add_subdirectory(figures)
add_subdirectory(report)
add_subdirectory(cli)

if(GRANSTUDY_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(GRANSTUDY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The layer rule (docs/architecture.md "Layers"), checked on the graph just made.
include(cmake/layers.cmake)
granstudy_check_layers()

# cmake --install build --prefix P: the binaries, the docs and the example studies.
include(GNUInstallDirs)
install(TARGETS granstudy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET granstudy-bench)
  install(TARGETS granstudy-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES README.md CHANGELOG.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES studies/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/granstudy/studies)
install(DIRECTORY studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/granstudy/studies FILES_MATCHING PATTERN "*.json"
  PATTERN "figures" EXCLUDE PATTERN "results" EXCLUDE)
