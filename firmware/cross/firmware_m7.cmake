# What the bare-metal Cortex-M7 images (firmware/cross, firmware/pil) share: C++17 without
# extensions, MinSizeRel by default, the portable flight software's sources and include folders,
# its warning flags, and the link without the C runtime's start files against a linker script.
# Included after project(); the toolchain file (arm-none-eabi.cmake) sets the core's flags.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

get_filename_component(TVC_FIRMWARE_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
file(GLOB TVC_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${TVC_FIRMWARE_DIR}/src/*.cpp)
include(${TVC_FIRMWARE_DIR}/gains_hash.cmake)

# tvc_firmware_m7_image(TARGET LINKER_SCRIPT GAINS_DIR SOURCE...): an .elf of the flight software
# and SOURCE... (startup, main), built with GAINS_DIR/tvc_gains.h, linked with LINKER_SCRIPT.
function(tvc_firmware_m7_image target linker_script gains_dir)
  add_executable(${target} ${TVC_FIRMWARE_SOURCES} ${ARGN})
  target_include_directories(${target} PRIVATE ${TVC_FIRMWARE_DIR}/include ${gains_dir})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wdouble-promotion)
  target_link_options(${target} PRIVATE -nostartfiles -T${linker_script})
  set_target_properties(${target} PROPERTIES LINK_DEPENDS ${linker_script})
  target_link_libraries(${target} PRIVATE m)
  tvc_gains_hash_definition(${target} ${TVC_FIRMWARE_DIR}/src/gains_tag.cpp ${gains_dir})
endfunction()
