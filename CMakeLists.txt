cmake_minimum_required(VERSION 3.20)
project(tvc_tune VERSION 0.1.0 DESCRIPTION "Thrust-vector-control tuning toolkit" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TVC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TVC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TVC_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang; scripts/ci_fuzz.sh)" OFF)
# The host build of the flight software (SIL harness, tests) compiles the reference header, the
# hand-chosen default gains, so no host result depends on what the last tuning run wrote into
# firmware/generated/tvc_gains.h: a SIL flight reads the header it flies at run time. The
# Cortex-M7 and Teensy builds compile firmware/generated (scripts/cross_build.sh).
set(TVC_HOST_GAINS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/firmware/reference" CACHE PATH
    "Directory holding the tvc_gains.h the host build of the flight software compiles")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(pugixml REQUIRED)  # RockSim .rse motors and OpenRocket .ork designs (XML)
# OpenRocket .ork designs (zip). Through pkg-config: Debian's libzip CMake package also wants the
# zipcmp/zipmerge tools, which libzip-dev does not install.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# ERA5 / ECMWF weather files (netCDF C library), read by the formats room only.
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)

# Warnings for everything we compile; -Werror is left to CI's choice of flags.
add_library(tvc_warnings INTERFACE)
target_compile_options(tvc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                              -Wno-sign-conversion)

add_subdirectory(firmware)
add_subdirectory(core)
add_subdirectory(tuner)

if(TVC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(TVC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
