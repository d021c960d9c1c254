# libFuzzer harnesses, one per parser (clang only: -DTVC_BUILD_FUZZERS=ON with clang++, the whole
# tree compiled with -fsanitize=fuzzer-no-link plus the sanitizers; scripts/ci_fuzz.sh).
set(fuzz_harnesses gains_header rasp rse ork airframe scenario set)
foreach(name ${fuzz_harnesses})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE tvc_tuner)
  target_compile_definitions(fuzz_${name} PRIVATE TVC_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_ork PRIVATE
                           TVC_ORK_MOTORS="${PROJECT_SOURCE_DIR}/tests/data/motors/ork_examples.eng")
set(log_formats tvc altos csv)
foreach(i RANGE 2)
  list(GET log_formats ${i} format)
  add_executable(fuzz_log_${format} fuzz_log.cpp)
  target_link_libraries(fuzz_log_${format} PRIVATE tvc_tuner)
  target_compile_definitions(fuzz_log_${format} PRIVATE FUZZ_LOG_FORMAT=${i}
                                                        TVC_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_options(fuzz_log_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
