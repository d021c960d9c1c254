# Portable flight software: C++17, no heap, no exceptions, no RTTI. The same sources build for the
# host (this file, linked into the SIL simulator and the tests) and for the Teensy 4.1's Cortex-M7
# (firmware/cross, built with firmware/cross/arm-none-eabi.cmake by scripts/cross_build.sh).
file(GLOB TVC_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tvc_firmware STATIC ${TVC_FIRMWARE_SOURCES})
target_include_directories(tvc_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${TVC_HOST_GAINS_DIR})
set_target_properties(tvc_firmware PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF LINKER_LANGUAGE CXX)
target_compile_options(tvc_firmware PRIVATE -fno-exceptions -fno-rtti -Wdouble-promotion)
target_link_libraries(tvc_firmware PRIVATE tvc_warnings)
include(${CMAKE_CURRENT_SOURCE_DIR}/gains_hash.cmake)
tvc_gains_hash_definition(tvc_firmware ${CMAKE_CURRENT_SOURCE_DIR}/src/gains_tag.cpp
                          ${TVC_HOST_GAINS_DIR})
