# Cortex-M7 cross build of the portable flight software: the same sources as the host library
# (firmware/src) plus a bare-metal image (startup, linker script for the i.MX RT1062's memories,
# a main that flies a synthetic profile through the FlightComputer into a static log buffer). It
# proves that the flight software builds with the Teensy core's flags and links without a heap or
# exceptions; scripts/cross_build.sh checks the symbols and prints the size.
#   cmake -S firmware/cross -B build-cross -DCMAKE_TOOLCHAIN_FILE=firmware/cross/arm-none-eabi.cmake
cmake_minimum_required(VERSION 3.20)
project(tvc_firmware_cross LANGUAGES C CXX)

include(${CMAKE_CURRENT_SOURCE_DIR}/firmware_m7.cmake)
set(TVC_GAINS_DIR "${TVC_FIRMWARE_DIR}/generated" CACHE PATH
    "Directory holding the tvc_gains.h the firmware is built with")

tvc_firmware_m7_image(tvc_firmware_m7.elf ${CMAKE_CURRENT_SOURCE_DIR}/imxrt1062.ld ${TVC_GAINS_DIR}
                      startup.cpp main.cpp)
target_link_options(tvc_firmware_m7.elf PRIVATE
                    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/tvc_firmware_m7.map)
