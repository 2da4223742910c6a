cmake_minimum_required(VERSION 3.25)
project(bounds_check VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FBV_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(FBV_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})

# Interval soundness depends on IEEE semantics: refuse flags that break them (toolchain.md section 4).
foreach(flags_var CMAKE_CXX_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_DEBUG CMAKE_CXX_FLAGS_RELWITHDEBINFO)
  if("${${flags_var}}" MATCHES "-ffast-math|-Ofast|-funsafe-math-optimizations|-ffinite-math-only")
    message(FATAL_ERROR "${flags_var} contains '${CMAKE_MATCH_0}', which breaks outward rounding of "
                        "the interval arithmetic. Remove it.")
  endif()
endforeach()

# All third-party dependencies, in one place (Debian packages listed in scripts/deps.txt).
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.2 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(FBV_MPFR REQUIRED IMPORTED_TARGET mpfr)  # PkgConfig::FBV_MPFR (prefix avoids CGAL's FindMPFR)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
# libgccjit (Debian libgccjit-12-dev) for the native tier of the expression language
# (clf/native_program.h): its header and library sit in GCC's private directories, found with
# `gcc -print-file-name=`. The library is dlopen'ed at the first compilation, so nothing links
# it. Without it the build is interpreter-only.
find_program(FBV_GCC_DRIVER NAMES gcc-12 gcc)
if(FBV_GCC_DRIVER)
  execute_process(COMMAND ${FBV_GCC_DRIVER} -print-file-name=include OUTPUT_VARIABLE fbv_gcc_include
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${FBV_GCC_DRIVER} -print-file-name=libgccjit.so OUTPUT_VARIABLE fbv_gccjit_so
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(FBV_GCC_DRIVER AND EXISTS "${fbv_gcc_include}/libgccjit.h" AND IS_ABSOLUTE "${fbv_gccjit_so}"
   AND EXISTS "${fbv_gccjit_so}")
  set(FBV_GCCJIT_HEADER "${fbv_gcc_include}/libgccjit.h")
  file(REAL_PATH "${fbv_gccjit_so}" FBV_GCCJIT_LIBRARY)  # the versioned file of the runtime package
  message(STATUS "libgccjit: ${FBV_GCCJIT_LIBRARY} (native tier of the expression language enabled)")
else()
  set(FBV_GCCJIT_HEADER "")
  message(STATUS "libgccjit not found (install libgccjit-12-dev): problem-file expressions are "
                 "interpreted only")
endif()
# The Python module (python/, docs/python.md) with pybind11 (Debian pybind11-dev, python3-dev).
# Debian's python3-numpy, python3-pytest and python3-sympy belong to the system interpreter, so it
# is preferred over another python3 first on PATH (pass -DPython_EXECUTABLE=... to choose).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
option(FBV_BUILD_PYTHON "Build the Python module bounds_check (pybind11)" ${pybind11_FOUND})
if(FBV_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "FBV_BUILD_PYTHON is ON but pybind11 was not found (install pybind11-dev python3-dev)")
endif()
if(FBV_BUILD_PYTHON)
  # The static libraries go into the extension module too. -fno-semantic-interposition keeps
  # GCC's inlining across functions of one file as without -fPIC.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endif()
if(FBV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(FBV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Version and git commit for provenance: regenerated at every build into one small .cc
# (bounds/version.h), so that a new commit does not recompile the tree.
set(FBV_VERSION_CC ${CMAKE_BINARY_DIR}/generated/version.cc)
add_custom_target(fbv_version_gen
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_SOURCE_DIR} -DDST=${FBV_VERSION_CC}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${FBV_VERSION_CC}
  COMMENT "Recording the git commit")

# Dependency order: bounds <- clf <- verify <- reports <- cli.
add_subdirectory(bounds)
add_subdirectory(clf)
add_subdirectory(verify)
add_subdirectory(reports)
add_subdirectory(cli)

if(FBV_BUILD_TESTS)
  enable_testing()
endif()
if(FBV_BUILD_PYTHON)
  add_subdirectory(python)
  message(STATUS "Python module bounds_check: PYTHONPATH=${CMAKE_BINARY_DIR}/python (${Python_EXECUTABLE})")
endif()

if(FBV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FBV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
