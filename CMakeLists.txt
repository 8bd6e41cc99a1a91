cmake_minimum_required(VERSION 3.19)
project(tracklab VERSION 0.2.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
option(TRACKLAB_WERROR "Treat warnings as errors (CI)" OFF)
if(TRACKLAB_WERROR)
  add_compile_options(-Werror)
endif()

# Instrumented builds (scripts/test --sanitize, scripts/fuzz): the flags go to the program,
# its libraries and the tests through this interface library, not to the build tools.
option(TRACKLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRACKLAB_FUZZ "Also build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
add_library(tracklab_instrumentation INTERFACE)
if(TRACKLAB_SANITIZE OR TRACKLAB_FUZZ)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                 -fno-omit-frame-pointer)
  if(TRACKLAB_FUZZ)
    if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "TRACKLAB_FUZZ needs clang (libFuzzer): configure with CC=clang")
    endif()
    list(APPEND sanitizers -fsanitize=fuzzer-no-link)
  endif()
  target_compile_options(tracklab_instrumentation INTERFACE ${sanitizers})
  target_link_options(tracklab_instrumentation INTERFACE -fsanitize=address,undefined)
endif()

find_package(OpenCL REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
# OpenMP parallelises the set-up over configurations and the benchmark's C reference; a
# build without it (clang without libomp, as for the fuzzers) runs those on one core.
find_package(OpenMP COMPONENTS C)
if(NOT OpenMP_C_FOUND)
  message(STATUS "OpenMP not found: set-up and the bench's C reference run on one core")
endif()
find_package(Threads REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED
          DOC "Directory holding Random123/philox.h (Debian: librandom123-dev)")

# The estimator list drives the build: one include per line for the kernels and the host,
# and one instance of the driver template per estimator for the host's C reference.
set(GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
set(ESTIMATOR_LIST ${CMAKE_SOURCE_DIR}/kernels/estimators/list.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ESTIMATOR_LIST})
file(STRINGS ${ESTIMATOR_LIST} estimator_lines REGEX "^TL_ESTIMATOR\\(")
set(estimator_files "/* Generated from kernels/estimators/list.h; do not edit. */\n")
set(driver_instances "${estimator_files}")
set(TRACKLAB_ESTIMATORS "")
foreach(line ${estimator_lines})
  string(REGEX REPLACE "^TL_ESTIMATOR\\( *[0-9]+ *, *([a-z_0-9]+) *\\).*" "\\1" name "${line}")
  list(APPEND TRACKLAB_ESTIMATORS ${name})
  string(APPEND estimator_files "#include \"${CMAKE_SOURCE_DIR}/kernels/estimators/${name}.h\"\n")
  string(APPEND driver_instances
         "#define TL_DRIVER_NAME ${name}\n#include \"${CMAKE_SOURCE_DIR}/kernels/tl_driver.h\"\n"
         "#undef TL_DRIVER_NAME\n")
endforeach()
file(CONFIGURE OUTPUT ${GENERATED_DIR}/tl_estimator_files.h CONTENT "${estimator_files}")
file(CONFIGURE OUTPUT ${GENERATED_DIR}/tl_driver_instances.h CONTENT "${driver_instances}")

# The colour convention of the maps, one JSON file that matplotlib reads too: a table for
# the C bare maps (host/io/map_style.h).
include(tools/map_style.cmake)
tracklab_map_style(${CMAKE_SOURCE_DIR}/python/tracklab/map_style.json
                   ${GENERATED_DIR}/map_style_table.c)

# The kernels travel inside the binary: their include tree, Random123 headers included, is
# inlined into one source at build time, so tracklab runs from any directory.
add_executable(embed_source tools/embed_source.c)
file(GLOB_RECURSE KERNEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.h
     ${CMAKE_SOURCE_DIR}/kernels/*.cl)
set(KERNEL_SOURCE_C ${GENERATED_DIR}/kernel_source.c)
add_custom_command(
  OUTPUT ${KERNEL_SOURCE_C}
  COMMAND embed_source ${KERNEL_SOURCE_C} tl_kernel_source ${CMAKE_SOURCE_DIR}/kernels/tracklab.cl
          ${GENERATED_DIR} ${RANDOM123_INCLUDE_DIR}
  DEPENDS embed_source ${KERNEL_FILES} ${GENERATED_DIR}/tl_estimator_files.h
  COMMENT "Embedding the OpenCL kernels")

# The source's git revision, for the outputs' provenance; checked at every build.
set(GIT_REVISION_C ${GENERATED_DIR}/git_revision.c)
add_custom_target(git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${GIT_REVISION_C}
          -P ${CMAKE_SOURCE_DIR}/tools/git_revision.cmake
  BYPRODUCTS ${GIT_REVISION_C}
  COMMENT "Reading the git revision")

# A copy of the tree that another build compiled may link that build's objects of the sources
# it leaves as they were (tests/figure_toy_estimator.sh adds estimators to a copy and
# compiles only what depends on them): TRACKLAB_PREBUILT_OBJECTS lists them, each named as
# the other build named it (.../CMakeFiles/TARGET.dir/SOURCE.o); a source without one is
# compiled.
set(TRACKLAB_PREBUILT_OBJECTS "" CACHE STRING
    "Objects of this tree's sources from another build of the same sources (a list), or empty")
foreach(object ${TRACKLAB_PREBUILT_OBJECTS})
  if(object MATCHES "\\.dir/(host/.+)\\.o$")
    set("TRACKLAB_PREBUILT_${CMAKE_MATCH_1}" ${object})
  endif()
endforeach()
# out: the sources, each replaced by its prebuilt object where there is one.
function(tracklab_sources out)
  set(chosen "")
  foreach(source ${ARGN})
    if(DEFINED "TRACKLAB_PREBUILT_${source}")
      list(APPEND chosen "${TRACKLAB_PREBUILT_${source}}")
    else()
      list(APPEND chosen ${source})
    endif()
  endforeach()
  set(${out} ${chosen} PARENT_SCOPE)
endfunction()

tracklab_sources(core_sources
  host/core/places.c
  host/core/clock.c
  host/core/columns.c
  host/core/estimator.c
  host/core/estimator_kit.c
  host/core/fail.c
  host/core/metadata.c
  host/core/moments.c
  host/core/optimise.c
  host/core/plane.c
  host/core/poisson.c
  host/core/precision.c
  host/core/profile.c
  host/core/profile_grid.c
  host/core/quadrature.c
  host/core/reference_math.c
  host/core/result.c
  host/core/run.c
  host/core/run_state.c
  host/core/segments.c
  host/core/signals.c
  host/core/text.c
  host/cl/ceiling.c
  host/cl/cl_device.c
  host/cl/cl_status.c
  host/cl/device_runner.c
  host/cl/grid_bricks.c
  host/cl/host_reference.c
  host/cl/host_reference_f32.c
  host/cl/host_reference_f64.c
  host/cl/kernel_data.c
  host/cl/program_cache.c
  host/cl/progress.c
  host/cl/run_loop.c
  host/io/colormap.c
  host/io/csv_writer.c
  host/io/exr_output.c
  host/io/exr_writer.c
  host/io/json.c
  host/io/output_files.c
  host/io/partial.c
  host/io/partial_run.c
  host/io/map_style.c
  host/io/png_file.c
  host/io/png_map.c
  host/io/previews.c)
add_library(tracklab_core STATIC ${core_sources} ${KERNEL_SOURCE_C}
                                 ${GENERATED_DIR}/map_style_table.c ${GIT_REVISION_C})
add_dependencies(tracklab_core git_revision)
target_include_directories(tracklab_core PUBLIC ${CMAKE_SOURCE_DIR}/host ${GENERATED_DIR}
                                                ${RANDOM123_INCLUDE_DIR})
target_compile_definitions(tracklab_core PUBLIC TRACKLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(tracklab_core PUBLIC OpenCL::OpenCL OpenEXR::OpenEXRCore PNG::PNG
                                           ZLIB::ZLIB Threads::Threads m tracklab_instrumentation)
if(OpenMP_C_FOUND)
  target_link_libraries(tracklab_core PUBLIC OpenMP::OpenMP_C)
else()
  target_compile_options(tracklab_core PUBLIC -Wno-unknown-pragmas)
endif()

# Volumes: the host's grids, exact ray functions and majorant grids, in C; the OpenVDB and
# NanoVDB readers are the only C++, one translation unit each behind a C interface.
enable_language(CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED DOC "Debian: libopenvdb-dev")
find_path(NANOVDB_INCLUDE_DIR nanovdb/NanoVDB.h REQUIRED DOC "Debian: libnanovdb-dev")
find_path(BOOST_INCLUDE_DIR boost/version.hpp REQUIRED DOC "OpenVDB's headers need them (libboost-dev)")
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_library(TBB_LIBRARY tbb REQUIRED)
find_library(IMATH_LIBRARY Imath REQUIRED)
# The two C++ units, behind their C interface (volume/volume_file.h). NanoVDB's, header-only,
# is linked in (as objects where prebuilt); OpenVDB's is a module the program loads on first
# use (host/volume/openvdb_module.c), since loading libopenvdb cost every process some 50 ms.
tracklab_sources(nanovdb_file_sources host/volume/nanovdb_file.cpp)
if(nanovdb_file_sources MATCHES "\\.cpp$")
  add_library(tracklab_vdb_files OBJECT host/volume/nanovdb_file.cpp)
  target_include_directories(tracklab_vdb_files SYSTEM PRIVATE ${NANOVDB_INCLUDE_DIR})
  target_link_libraries(tracklab_vdb_files PRIVATE tracklab_core)
  set(VDB_FILE_OBJECTS $<TARGET_OBJECTS:tracklab_vdb_files>)
else()
  set(VDB_FILE_OBJECTS ${nanovdb_file_sources})
endif()
tracklab_sources(openvdb_module_sources host/volume/openvdb_file.cpp)
add_library(tracklab_openvdb MODULE ${openvdb_module_sources})
target_include_directories(tracklab_openvdb PRIVATE ${CMAKE_SOURCE_DIR}/host)
target_include_directories(tracklab_openvdb SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR}
                                                           ${BOOST_INCLUDE_DIR})
target_link_libraries(tracklab_openvdb PRIVATE ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
set_target_properties(tracklab_openvdb PROPERTIES PREFIX "" LINKER_LANGUAGE CXX
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
include(GNUInstallDirs)
file(RELATIVE_PATH MODULE_DIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/tracklab)
set_source_files_properties(host/volume/openvdb_module.c PROPERTIES COMPILE_DEFINITIONS
                            TRACKLAB_MODULE_DIR_FROM_BIN="${MODULE_DIR_FROM_BIN}")
tracklab_sources(volume_sources
  host/volume/builtin_volumes.c
  host/volume/device_grid.c
  host/volume/majorant_grid.c
  host/volume/vdb_layout.c
  host/volume/volume.c
  host/volume/volume_ray.c
  host/volume/volume_source.c
  host/volume/volume_view.c
  host/volume/openvdb_module.c)
add_library(tracklab_volume STATIC ${volume_sources} ${VDB_FILE_OBJECTS})
target_link_libraries(tracklab_volume PUBLIC tracklab_core ${CMAKE_DL_LIBS})

# The command line: a library (the fuzz harnesses drive its parser) and main.
tracklab_sources(cli_sources
  host/cli/arguments.c
  host/cli/command_advise.c
  host/cli/advise_calibrate.c
  host/cli/advise_grid.c
  host/cli/advise_output.c
  host/cli/cost_cache.c
  host/cli/cost_fit.c
  host/cli/image_measurement.c
  host/cli/command_bench.c
  host/cli/command_info.c
  host/cli/command_merge.c
  host/cli/command_figure.c
  host/cli/command_plot.c
  host/cli/command_profile.c
  host/cli/command_render.c
  host/cli/command_sweep.c
  host/cli/command_volumes.c
  host/cli/option_table.c
  host/cli/python_tools.c
  host/cli/render_job.c
  host/cli/run_request.c
  host/cli/values.c
  host/cli/volume_request.c)
add_library(tracklab_cli STATIC ${cli_sources})
target_link_libraries(tracklab_cli PUBLIC tracklab_core tracklab_volume)
set(TRACKLAB_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with the project's plotting package (python/) and its requirements")
target_compile_definitions(tracklab_cli PRIVATE TRACKLAB_DEFAULT_PYTHON="${TRACKLAB_PYTHON}"
                                        TRACKLAB_SOURCE_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")
add_executable(tracklab host/cli/main.c)
target_link_libraries(tracklab PRIVATE tracklab_cli)
set_target_properties(tracklab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(tracklab tracklab_openvdb) # a program built is one that reads .vdb files
if(TRACKLAB_PREBUILT_OBJECTS) # a library of objects alone has no language of its own
  set_target_properties(tracklab_core tracklab_volume tracklab_cli PROPERTIES LINKER_LANGUAGE C)
endif()
if(NOT TARGET tracklab_vdb_files) # objects alone do not tell CMake to link the C++ runtime
  set_target_properties(tracklab PROPERTIES LINKER_LANGUAGE CXX)
endif()

# The manual page comes from the option table (tracklab help --man), so it cannot drift.
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/tracklab.1
  COMMAND tracklab help --man > ${CMAKE_BINARY_DIR}/tracklab.1
  DEPENDS tracklab
  COMMENT "Writing the manual page tracklab.1")
add_custom_target(man_page ALL DEPENDS ${CMAKE_BINARY_DIR}/tracklab.1)

# Installed: the program, its manual page, its OpenVDB module (PREFIX/lib/tracklab,
# host/volume/openvdb_module.c) and the plotting package where the program looks for it
# (PREFIX/share/tracklab/python, host/cli/python_tools.c).
install(TARGETS tracklab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS tracklab_openvdb LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tracklab)
install(FILES ${CMAKE_BINARY_DIR}/tracklab.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(DIRECTORY python/tracklab DESTINATION ${CMAKE_INSTALL_DATADIR}/tracklab/python
        PATTERN "__pycache__" EXCLUDE)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
