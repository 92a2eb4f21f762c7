cmake_minimum_required(VERSION 3.25)
project(granular VERSION 0.1.0 DESCRIPTION "Live 2D granular rigidity-transition visualiser" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# ccache (Debian's, installed by .ci/deps) where there is one: CI builds four
# configurations of a fresh clone, and a rebuild of unchanged sources is a copy.
find_program(GRANULAR_CCACHE ccache)
# Paths relative to the source tree, so that a clone elsewhere hits the same cache.
if(GRANULAR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=true
      ${GRANULAR_CCACHE})
endif()

option(GRANULAR_BUILD_TESTS "Build the test suite" ON)
option(GRANULAR_BUILD_BENCHMARKS "Build the benchmark executables" ON)
option(GRANULAR_BUILD_FUZZERS "Build only the engine and its libFuzzer targets (clang; the fuzz preset)" OFF)

# The Python module (python/): on by default where Debian's pybind11 is found.
# Debian's interpreter, not the first python3 on PATH (a pyenv one has no numpy),
# unless one is named with -DPython3_EXECUTABLE=...; the tests run with the same.
if(NOT GRANULAR_BUILD_FUZZERS)
  if(NOT DEFINED Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
endif()
set(GRANULAR_PYTHON_DEFAULT OFF)
if(pybind11_FOUND)
  set(GRANULAR_PYTHON_DEFAULT ON)
endif()
option(GRANULAR_BUILD_PYTHON "Build the Python module (import granular; python/)" ${GRANULAR_PYTHON_DEFAULT})

# Reproducibility: the same scene and seed must give the same bits on every
# x86-64 machine, so no fused multiply-add contraction and no -march=native.
# -fno-trapping-math and -fno-math-errno change no value: nothing here reads the
# floating-point exception flags or errno, and they let the compiler turn a
# select in a loop (a wrap at the periodic seam, a pair that does not touch) into
# a vector blend and a square root into one instruction, so loops vectorise.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-trapping-math -fno-math-errno)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)  # every message and label that carries a number
find_package(Threads REQUIRED)
# The vibrational spectrum's lowest modes (shift-invert Lanczos), header-only.
find_package(spectra 1.0 REQUIRED CONFIG)
# CHOLMOD (SuiteSparse; Debian 12's ships no CMake files): the moduli's
# supernodal Cholesky on large backbones. Without it the engine uses Eigen's LDL^T.
find_path(GRANULAR_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
find_library(GRANULAR_CHOLMOD_LIBRARY cholmod)
find_library(GRANULAR_SUITESPARSECONFIG_LIBRARY suitesparseconfig)
# LAPACK's divide-and-conquer symmetric eigensolver (through LAPACKE; Debian's
# OpenBLAS provides LAPACK): the whole vibrational spectrum, 6x Eigen's speed at
# 2000 x 2000. Without it the engine uses Eigen's.
find_path(GRANULAR_LAPACKE_INCLUDE lapacke.h)
find_library(GRANULAR_LAPACKE_LIBRARY lapacke)
find_package(LAPACK)

add_subdirectory(engine)
if(GRANULAR_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(app)

if(GRANULAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# After enable_testing(): its pytest run is a CTest test.
if(GRANULAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
