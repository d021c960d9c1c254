# tvc-tune: the tuner, in rooms with one-way dependencies (docs/ARCHITECTURE.md):
#   cli -> tune, fit, identify -> report -> campaign, formats -> base -> tvc_core -> tvc_fw
# Each room is a static library that links only the rooms below it and the packages it uses;
# tvc_tuner is all of them, for the tests, benchmarks and fuzzers.
set(TVC_TUNER_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)

function(tvc_tuner_room room)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${room}/*.cpp)
  list(FILTER sources EXCLUDE REGEX ".*/main\\.cpp$")
  add_library(tvc_tuner_${room} STATIC ${sources} ${ARGN})
  target_include_directories(tvc_tuner_${room} PUBLIC ${TVC_TUNER_INCLUDE})
  target_link_libraries(tvc_tuner_${room} PRIVATE tvc_warnings)
endfunction()

# base: file reading, the output contract (staged outputs published together), processes (MPI),
# the tool's version and source revision.
set(TVC_REVISION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
add_custom_target(tvc_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${TVC_REVISION_SOURCE} -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${TVC_REVISION_SOURCE}
  COMMENT "source revision" VERBATIM)
tvc_tuner_room(base ${TVC_REVISION_SOURCE})
add_dependencies(tvc_tuner_base tvc_revision)
target_link_libraries(tvc_tuner_base PUBLIC fmt::fmt)

# MPI (optional): flights split over processes under mpirun/srun (base/distributed.hpp). On by
# default when an MPI implementation is installed (Debian: libopenmpi-dev).
option(TVC_WITH_MPI "Split Monte Carlo flights over MPI processes when launched by mpirun" ON)
if(TVC_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(TVC_WITH_MPI AND MPI_C_FOUND)
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/base/distributed.cpp APPEND PROPERTY
               COMPILE_DEFINITIONS TVC_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(tvc_tuner_base PRIVATE MPI::MPI_C)
  set(TVC_HAVE_MPI ON PARENT_SCOPE)
  message(STATUS "tvc-tune: MPI ${MPI_C_VERSION} (mpirun: ${MPIEXEC_EXECUTABLE})")
else()
  set(TVC_HAVE_MPI OFF PARENT_SCOPE)
  message(STATUS "tvc-tune: without MPI (one process)")
endif()
set(TVC_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)

# formats: every file format in and out (airframe and scenario TOML, motors, OpenRocket designs,
# flight logs, the generated header, CSV, JSON, TOML edits).
tvc_tuner_room(formats)
target_compile_definitions(tvc_tuner_formats PRIVATE TVC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tvc_tuner_formats PUBLIC tvc_tuner_base tvc_core nlohmann_json::nlohmann_json
                                        PRIVATE tomlplusplus::tomlplusplus pugixml::pugixml
                                                PkgConfig::LIBZIP PkgConfig::NETCDF)

# campaign: sets of SIL flights and what is measured on them (Monte Carlo on OpenMP threads and
# MPI processes, objectives, stability margins, processor in the loop).
tvc_tuner_room(campaign)
target_link_libraries(tvc_tuner_campaign PUBLIC tvc_tuner_base tvc_core PRIVATE OpenMP::OpenMP_CXX)

# report: the reports the commands write (JSON and CSV of flights, evaluations, margins).
tvc_tuner_room(report)
target_link_libraries(tvc_tuner_report PUBLIC tvc_tuner_campaign tvc_tuner_formats)

# tune: the gains that minimise an objective under margin constraints (NLopt).
tvc_tuner_room(tune)
target_link_libraries(tvc_tuner_tune PUBLIC tvc_tuner_report tvc_tuner_campaign tvc_tuner_formats
                                     PRIVATE NLopt::nlopt)

# fit: C_d and v_e from a logged flight (Ceres).
tvc_tuner_room(fit)
target_link_libraries(tvc_tuner_fit PUBLIC tvc_tuner_formats tvc_core PRIVATE Ceres::ceres)

# identify: the pitch/yaw plant of the flown loop from the flight computer's log (Ceres).
tvc_tuner_room(identify)
target_link_libraries(tvc_tuner_identify PUBLIC tvc_tuner_formats tvc_core PRIVATE Ceres::ceres)

# cli: the subcommands (argument structs of cli/commands.hpp) and what they share (cli/world.hpp).
tvc_tuner_room(cli)
target_link_libraries(tvc_tuner_cli PUBLIC tvc_tuner_tune tvc_tuner_fit tvc_tuner_identify
                                    tvc_tuner_report
                                    tvc_tuner_campaign tvc_tuner_formats)

add_library(tvc_tuner INTERFACE)
target_link_libraries(tvc_tuner INTERFACE tvc_tuner_cli)

add_executable(tvc-tune ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
target_link_libraries(tvc-tune PRIVATE tvc_tuner_cli CLI11::CLI11 tvc_warnings)

# Installation: PREFIX/bin/tvc-tune finds PREFIX/share/tvc-tune/data beside it (FindDataDir tries
# ../share/tvc-tune/data relative to the executable), and the committed header as the default
# gains at PREFIX/share/tvc-tune/firmware/generated/tvc_gains.h (DefaultGainsHeaderPath: beside
# the data directory). The paths are fixed (bin, share) because the lookup is.
install(TARGETS tvc-tune RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION share/tvc-tune/data)
install(FILES ${PROJECT_SOURCE_DIR}/firmware/generated/tvc_gains.h
        DESTINATION share/tvc-tune/firmware/generated)
# The hand-chosen reference header: robustness's default --against, preflight's start.
install(FILES ${PROJECT_SOURCE_DIR}/firmware/reference/tvc_gains.h
        DESTINATION share/tvc-tune/firmware/reference)
file(GLOB TVC_PLOT_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot_*.py)
install(PROGRAMS ${TVC_PLOT_SCRIPTS} DESTINATION share/tvc-tune/scripts)
