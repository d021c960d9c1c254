# Processor-in-the-loop image: the flight software cross-built for the Cortex-M7 exactly as in
# firmware/cross (same toolchain file, flags and sources), with a main that takes its inputs from
# the host simulator and returns its outputs over ARM semihosting, for QEMU's mps2-an500.
#   cmake -S firmware/pil -B build-pil -DCMAKE_TOOLCHAIN_FILE=firmware/cross/arm-none-eabi.cmake
cmake_minimum_required(VERSION 3.20)
project(tvc_firmware_pil LANGUAGES C CXX)

include(${CMAKE_CURRENT_SOURCE_DIR}/../cross/firmware_m7.cmake)
set(TVC_GAINS_DIR "${TVC_FIRMWARE_DIR}/reference" CACHE PATH
    "Directory holding the tvc_gains.h the firmware is built with")

tvc_firmware_m7_image(tvc_pil_m7.elf ${CMAKE_CURRENT_SOURCE_DIR}/pil.ld ${TVC_GAINS_DIR}
                      ${TVC_FIRMWARE_DIR}/cross/startup.cpp main.cpp)
