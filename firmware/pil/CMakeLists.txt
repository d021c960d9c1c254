# Processor-in-the-loop image: the flight software cross-built for the Cortex-M7 exactly as in
# firmware/cross (same toolchain file, flags and sources), with a main that takes its inputs from
# the host simulator and returns its outputs over ARM semihosting, for QEMU's mps2-an500.
#   cmake -S firmware/pil -B build-pil -DCMAKE_TOOLCHAIN_FILE=firmware/cross/arm-none-eabi.cmake
cmake_minimum_required(VERSION 3.20)
project(tvc_firmware_pil LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

get_filename_component(TVC_FIRMWARE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(TVC_GAINS_DIR "${TVC_FIRMWARE_DIR}/reference" CACHE PATH
    "Directory holding the tvc_gains.h the firmware is built with")

file(GLOB TVC_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${TVC_FIRMWARE_DIR}/src/*.cpp)
add_executable(tvc_pil_m7.elf ${TVC_FIRMWARE_SOURCES} ${TVC_FIRMWARE_DIR}/cross/startup.cpp
               main.cpp)
target_include_directories(tvc_pil_m7.elf PRIVATE ${TVC_FIRMWARE_DIR}/include ${TVC_GAINS_DIR})
target_compile_options(tvc_pil_m7.elf PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                              -Wno-sign-conversion -Wdouble-promotion)
target_link_options(tvc_pil_m7.elf PRIVATE -nostartfiles -T${CMAKE_CURRENT_SOURCE_DIR}/pil.ld)
set_target_properties(tvc_pil_m7.elf PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pil.ld)
target_link_libraries(tvc_pil_m7.elf PRIVATE m)
