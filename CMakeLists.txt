cmake_minimum_required(VERSION 3.18)
project(tracklab VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

find_package(OpenCL REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED
          DOC "Directory holding Random123/philox.h (Debian: librandom123-dev)")

# The kernels travel inside the binary: their include tree, Random123 headers included, is
# inlined into one source at build time, so tracklab runs from any directory.
add_executable(embed_source host/embed_source.c)
file(GLOB_RECURSE KERNEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.h
     ${CMAKE_SOURCE_DIR}/kernels/*.cl)
set(KERNEL_SOURCE_C ${CMAKE_BINARY_DIR}/generated/kernel_source.c)
add_custom_command(
  OUTPUT ${KERNEL_SOURCE_C}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND embed_source ${KERNEL_SOURCE_C} tl_kernel_source
          ${CMAKE_SOURCE_DIR}/kernels/tracklab.cl ${RANDOM123_INCLUDE_DIR}
  DEPENDS embed_source ${KERNEL_FILES}
  COMMENT "Embedding the OpenCL kernels")

add_library(tracklab_core STATIC
  host/analytic.c
  host/cl_device.c
  host/colormap.c
  host/command_figure.c
  host/command_render.c
  host/csv_writer.c
  host/device_runner.c
  host/exr_output.c
  host/exr_writer.c
  host/fail.c
  host/host_runner.c
  host/options.c
  host/output_files.c
  host/plane.c
  host/plane_result.c
  host/png_preview.c
  host/previews.c
  host/profile.c
  host/progress.c
  host/quadrature.c
  host/render.c
  host/run_options.c
  ${KERNEL_SOURCE_C})
target_include_directories(tracklab_core PUBLIC ${CMAKE_SOURCE_DIR}/host ${RANDOM123_INCLUDE_DIR})
target_compile_definitions(tracklab_core PUBLIC TRACKLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(tracklab_core PUBLIC OpenCL::OpenCL OpenEXR::OpenEXRCore PNG::PNG
                                           OpenMP::OpenMP_C m)

add_executable(tracklab host/main.c host/command_bench.c)
target_link_libraries(tracklab PRIVATE tracklab_core)
set_target_properties(tracklab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
