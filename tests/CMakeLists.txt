include(GoogleTest)

# One GoogleTest program per part of the tree; every *.cpp in the folder belongs to it.
set(test_lib_core tvc_core)
set(test_lib_firmware tvc_firmware)
set(test_lib_tuner tvc_tuner)
foreach(part core firmware tuner)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp)
  if(sources)
    add_executable(test_${part} ${sources})
    target_link_libraries(test_${part} PRIVATE ${test_lib_${part}} GTest::gtest_main tvc_warnings)
    target_compile_definitions(test_${part} PRIVATE TVC_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                                    TVC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(test_${part} DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()
if(TARGET test_core)
  target_link_libraries(test_core PRIVATE Ceres::ceres)
endif()
if(TARGET test_tuner)
  # The weather reader's test reads the netCDF file itself, beside the reader.
  target_link_libraries(test_tuner PRIVATE PkgConfig::NETCDF)
endif()
if(TARGET test_tuner)
  target_link_libraries(test_tuner PRIVATE PkgConfig::LIBZIP)  # hostile .ork archives
endif()

if(TVC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(bench_sources)
    add_executable(tvc_bench ${bench_sources})
    target_link_libraries(tvc_bench PRIVATE tvc_tuner benchmark::benchmark_main tvc_warnings)
    target_compile_definitions(tvc_bench PRIVATE TVC_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  endif()
endif()

# The command line end to end (bad input, interruption, header regeneration and firmware build).
add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tuner/cli_test.sh $<TARGET_FILE:tvc-tune>
                 ${PROJECT_SOURCE_DIR})

# docs/FORMATS.md's key references ("Airframe file", "Scenario file") are the loader's schema.
add_test(NAME docs_keys COMMAND ${PROJECT_SOURCE_DIR}/scripts/readme_keys.sh $<TARGET_FILE:tvc-tune>
                                ${PROJECT_SOURCE_DIR}/docs/FORMATS.md)

# Every link and file reference in README.md, firmware/README.md and docs/, and every docs page
# and section a code comment cites, resolves inside the repository.
add_test(NAME docs_links
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_docs_links.sh ${PROJECT_SOURCE_DIR})
# The check fails, naming file and line, on a tree with broken references (tests/docs_links/broken):
# a missing page, a missing anchor, a missing file, a missing section cited in a comment, a
# comment citing a page that does not exist.
add_test(NAME docs_links_catches_broken
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_docs_links.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/docs_links/broken)
set_tests_properties(docs_links_catches_broken PROPERTIES PASS_REGULAR_EXPRESSION
  "README[.]md:4: link [(]docs/MISSING[.]md[)][^\n]*\nREADME[.]md:5: link [(]docs/GUIDE[.]md#no-such-section[)][^\n]*\nREADME[.]md:6: path src/b[.]cpp[^\n]*\nsrc/a[.]cpp:1: cites docs/GUIDE[.]md, \"Installation\"[^\n]*\nsrc/a[.]cpp:2: cites DESIGN[.]md[^\n]*\ncheck_docs_links: 5 reference")

# The committed finless example: its tuned header meets the margins and loses no flight.
add_test(NAME finless_example
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tuner/finless_example_test.sh $<TARGET_FILE:tvc-tune>
                 ${PROJECT_SOURCE_DIR})

# The tuning corpus: each committed tuned header meets its airframe's margins and loses no flight.
add_test(NAME corpus
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tuner/corpus_test.sh $<TARGET_FILE:tvc-tune>
                 ${PROJECT_SOURCE_DIR})

# scripts/flash.sh --dry-run: GO flashes (prints the loader's command), NO-GO does not (an image of
# another header, a forced header).
add_test(NAME flash_dry_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tuner/flash_test.sh $<TARGET_FILE:tvc-tune>
                 ${PROJECT_SOURCE_DIR})

# The plotting scripts on real outputs of the tool (Python 3 + the distribution's matplotlib).
add_test(NAME plot_scripts COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_plots.sh $<TARGET_FILE:tvc-tune>)

# The same results under mpirun -np 2 as in one process (when the build has MPI).
if(TVC_HAVE_MPI AND TVC_MPIEXEC)
  add_test(NAME mpi_end_to_end
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tuner/mpi_test.sh $<TARGET_FILE:tvc-tune> ${TVC_MPIEXEC})
endif()

# `cmake --install` into a temporary prefix; the installed binary run from another directory.
add_test(NAME install_tree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tuner/install_test.sh
                                   ${CMAKE_BINARY_DIR})

# SIGINT and SIGKILL at random moments of small tuning runs: the header old or complete, no
# temporary file left (the short version; scripts/signal_soak.sh BINARY 100 is the long one).
add_test(NAME signal_soak COMMAND ${PROJECT_SOURCE_DIR}/scripts/signal_soak.sh $<TARGET_FILE:tvc-tune> 8)
