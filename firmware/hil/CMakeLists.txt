# Hardware-in-the-loop image for QEMU's mps2-an500: the flight software cross-built for the
# Cortex-M7 exactly as in firmware/cross and firmware/pil (same toolchain file, flags, sources,
# start-up and memory map), with a main that exchanges the HIL frames (tvc/fw/hil_link.hpp) with
# the host over the board's UART0, polled. scripts/ci_hil.sh builds it:
#   cmake -S firmware/hil -B build-hil -DCMAKE_TOOLCHAIN_FILE=firmware/cross/arm-none-eabi.cmake
cmake_minimum_required(VERSION 3.20)
project(tvc_firmware_hil LANGUAGES C CXX)

include(${CMAKE_CURRENT_SOURCE_DIR}/../cross/firmware_m7.cmake)
set(TVC_GAINS_DIR "${TVC_FIRMWARE_DIR}/generated" CACHE PATH
    "Directory holding the tvc_gains.h the firmware is built with")

tvc_firmware_m7_image(tvc_hil_m7.elf ${TVC_FIRMWARE_DIR}/pil/pil.ld ${TVC_GAINS_DIR}
                      ${TVC_FIRMWARE_DIR}/cross/startup.cpp main.cpp)
