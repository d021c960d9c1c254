# tvc-tune: file formats, Monte Carlo, optimisation, fitting, header writer and the CLI.
file(GLOB TVC_TUNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER TVC_TUNER_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(tvc_tuner STATIC ${TVC_TUNER_SOURCES})
target_include_directories(tvc_tuner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(tvc_tuner PUBLIC TVC_VERSION="${PROJECT_VERSION}"
                                            TVC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tvc_tuner PUBLIC tvc_core Ceres::ceres NLopt::nlopt OpenMP::OpenMP_CXX
                                       fmt::fmt tomlplusplus::tomlplusplus CLI11::CLI11
                                       nlohmann_json::nlohmann_json
                                       pugixml::pugixml PkgConfig::LIBZIP
                                PRIVATE tvc_warnings)

# MPI (optional): flights split over processes under mpirun/srun (distributed.hpp). On by default
# when an MPI implementation is installed (Debian: libopenmpi-dev).
option(TVC_WITH_MPI "Split Monte Carlo flights over MPI processes when launched by mpirun" ON)
if(TVC_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(TVC_WITH_MPI AND MPI_C_FOUND)
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/distributed.cpp APPEND PROPERTY
               COMPILE_DEFINITIONS TVC_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(tvc_tuner PRIVATE MPI::MPI_C)
  set(TVC_HAVE_MPI ON PARENT_SCOPE)
  message(STATUS "tvc-tune: MPI ${MPI_C_VERSION} (mpirun: ${MPIEXEC_EXECUTABLE})")
else()
  set(TVC_HAVE_MPI OFF PARENT_SCOPE)
  message(STATUS "tvc-tune: without MPI (one process)")
endif()
set(TVC_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)

add_executable(tvc-tune ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
target_link_libraries(tvc-tune PRIVATE tvc_tuner tvc_warnings)

# The source revision goes into the generated header's provenance (read at configure time).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE TVC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR NOT TVC_GIT_REVISION)
  set(TVC_GIT_REVISION "unknown")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/gains.cpp PROPERTIES
                            COMPILE_DEFINITIONS "TVC_GIT_REVISION=\"${TVC_GIT_REVISION}\"")

# Installation: PREFIX/bin/tvc-tune finds PREFIX/share/tvc-tune/data beside it (FindDataDir tries
# ../share/tvc-tune/data relative to the executable), and the committed header as the default
# gains at PREFIX/share/tvc-tune/firmware/generated/tvc_gains.h (DefaultGainsHeaderPath: beside
# the data directory). The paths are fixed (bin, share) because the lookup is.
install(TARGETS tvc-tune RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION share/tvc-tune/data)
install(FILES ${PROJECT_SOURCE_DIR}/firmware/generated/tvc_gains.h
        DESTINATION share/tvc-tune/firmware/generated)
file(GLOB TVC_PLOT_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot_*.py)
install(PROGRAMS ${TVC_PLOT_SCRIPTS} DESTINATION share/tvc-tune/scripts)
