# The test suite: unit tests in C, command-line tests in bash, and statistical comparisons of
# rendered planes with the closed forms in tests/reference/ (scripts/reference.py). The
# estimator tests loop over kernels/estimators/list.h: a new estimator is tested without
# editing this file (its reference planes are used where tests/reference/NAME/ exists).
# Everything runs on the default OpenCL device (PoCL's CPU device where there is no GPU);
# the portability subset also on Mesa's rusticl where it is installed.

set(TRACKLAB $<TARGET_FILE:tracklab>)
# The build's own PoCL cache, program cache (host/cl/program_cache.h) and OpenVDB module (the
# test programs in tests/ have none beside them), and PoCL's work-group function compiled
# once per kernel, not once per local size (a compile saved wherever a test runs a second
# local size, some 90 s of a cold suite's test time); tests/work_group_specialization.sh
# holds it to the specialised build's bits.
set(TEST_ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache"
                     "TRACKLAB_PROGRAM_CACHE=${CMAKE_BINARY_DIR}/program-cache"
                     "TRACKLAB_OPENVDB_MODULE=$<TARGET_FILE:tracklab_openvdb>"
                     "POCL_WORK_GROUP_SPECIALIZATION=0")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/pocl-cache)
set(REFERENCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/reference)

function(tracklab_unit_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE tracklab_core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name} ${CMAKE_CURRENT_BINARY_DIR}/${name}.out)
endfunction()

tracklab_unit_test(test_references)
tracklab_unit_test(test_optimise)
tracklab_unit_test(test_moments)
tracklab_unit_test(test_table_eval)
tracklab_unit_test(test_precision)
tracklab_unit_test(test_text_json)
tracklab_unit_test(test_layout)
tracklab_unit_test(test_exr_writer exr_reader.c)
tracklab_unit_test(test_png_map png_reader.c)
tracklab_unit_test(test_philox_lanes)
tracklab_unit_test(test_philox_device)
tracklab_unit_test(test_accumulate_device)
tracklab_unit_test(test_profile_units)
tracklab_unit_test(test_jackknife_moments)
tracklab_unit_test(test_planning_bounds)
tracklab_unit_test(test_segment_steps)
add_executable(test_exr_matches_csv test_exr_matches_csv.c csv_table.c exr_reader.c)
target_link_libraries(test_exr_matches_csv PRIVATE tracklab_core)
target_include_directories(test_exr_matches_csv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Crafted partial results (tests/crafted_partials.sh) and the partial fuzzer share the editor.
add_executable(craft_partial fuzz/craft_partial.c fuzz/tlp_edit.c)
target_link_libraries(craft_partial PRIVATE ZLIB::ZLIB m)

add_executable(check_plane check_plane.c csv_table.c)
target_link_libraries(check_plane PRIVATE m)

function(tracklab_script_test name script)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${TRACKLAB} ${ARGN})
endfunction()

tracklab_script_test(cli_errors cli_errors.sh)
tracklab_script_test(profile_reader profile_reader.sh)
tracklab_script_test(output_safety output_safety.sh)
tracklab_script_test(precision_limits precision_limits.sh $<TARGET_FILE:check_plane>)
tracklab_script_test(check_plane_tiles check_plane_tiles.sh $<TARGET_FILE:check_plane>
                     ${REFERENCE_DIR})
tracklab_script_test(interruption interruption.sh)
tracklab_script_test(checkpoint_resume checkpoint_resume.sh)
tracklab_script_test(split_merge split_merge.sh $<TARGET_FILE:test_exr_matches_csv>)
tracklab_script_test(image_parts image_parts.sh $<TARGET_FILE:test_exr_matches_csv>)
tracklab_script_test(crafted_partials crafted_partials.sh $<TARGET_FILE:craft_partial>
                     ${TRACKLAB_PYTHON})
tracklab_script_test(two_devices two_devices.sh)
tracklab_script_test(exr_matches_csv exr_matches_csv.sh $<TARGET_FILE:test_exr_matches_csv>)
tracklab_script_test(identities identities.sh)
tracklab_script_test(planning_bounds planning_bounds.sh)
tracklab_script_test(lane_widths lane_widths.sh)
tracklab_script_test(work_group_specialization work_group_specialization.sh)
tracklab_script_test(program_cache program_cache.sh)
tracklab_script_test(cli_polish cli_polish.sh)
tracklab_script_test(bench_ceiling bench_ceiling.sh)
tracklab_script_test(advise_volume advise_volume.sh)
tracklab_script_test(advise advise.sh ${TRACKLAB_PYTHON})
tracklab_script_test(figure_command figure_command.sh ${TRACKLAB_PYTHON})
tracklab_script_test(skip_rule skip_rule.sh)
add_test(NAME readme_estimators COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_estimators.py
                                        ${PROJECT_SOURCE_DIR}/README.md ${TRACKLAB})
add_test(NAME readme_map_style COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_map_style.py
                                       ${PROJECT_SOURCE_DIR}/README.md
                                       ${PROJECT_SOURCE_DIR}/python/tracklab/map_style.json)
tracklab_script_test(slurm slurm.sh ${PROJECT_SOURCE_DIR}/scripts/slurm)
tracklab_script_test(slurm_paths slurm_paths.sh ${PROJECT_SOURCE_DIR}/scripts/slurm)
set_tests_properties(slurm two_devices PROPERTIES SKIP_RETURN_CODE 77)

# Every estimator: batch independence, the kernel against the host's C build, and its
# closed forms (reference planes, a CSV profile) or, without them, unbiasedness.
foreach(estimator ${TRACKLAB_ESTIMATORS})
  tracklab_script_test(batch_independence_${estimator} batch_independence.sh ${estimator})
  tracklab_script_test(kernel_matches_host_${estimator} kernel_matches_host.sh ${estimator})
  if(EXISTS ${REFERENCE_DIR}/${estimator})
    foreach(profile const ramp_up ramp_down step bump spike hole cos expfall)
      foreach(column "0.25;T25" "0.05;T05")
        list(GET column 0 transmittance)
        list(GET column 1 tag)
        tracklab_script_test(reference_${estimator}_${profile}_${tag} reference_plane.sh
                             $<TARGET_FILE:check_plane> ${estimator} ${profile} ${transmittance}
                             ${REFERENCE_DIR}/${estimator}/${profile}_${tag}.csv)
      endforeach()
    endforeach()
    tracklab_script_test(csv_profile_${estimator} csv_profile.sh $<TARGET_FILE:check_plane>
                         ${estimator} ${REFERENCE_DIR}/${estimator}/bump_T25.csv)
  else()
    tracklab_script_test(unbiased_${estimator} unbiasedness.sh $<TARGET_FILE:check_plane>
                         ${estimator})
  endif()
endforeach()

# RRT's other kernel variants against the closed forms, on a smooth and a heavy-tailed
# profile: Poisson sampling, one and four lanes, double precision, float-float sums.
foreach(variant "poisson;--sampling;poisson" "lanes1;--lanes;1" "lanes4_poisson;--lanes;4;--sampling;poisson"
                "double;--precision;double" "float_float;--accumulate;float-float")
  list(POP_FRONT variant name)
  foreach(profile bump spike)
    tracklab_script_test(reference_rrt_${profile}_T05_${name} reference_plane.sh
                         $<TARGET_FILE:check_plane> rrt ${profile} 0.05
                         ${REFERENCE_DIR}/rrt/${profile}_T05.csv ${variant})
  endforeach()
endforeach()

# The portability subset on Mesa's rusticl (llvmpipe, no fp64), where installed.
tracklab_script_test(rusticl rusticl.sh $<TARGET_FILE:check_plane> ${REFERENCE_DIR}
                     $<TARGET_FILE:test_accumulate_device>)
set_tests_properties(rusticl PROPERTIES SKIP_RETURN_CODE 77)

tracklab_script_test(gpu_reference gpu_reference.sh $<TARGET_FILE:check_plane> ${REFERENCE_DIR})
set_tests_properties(gpu_reference PROPERTIES SKIP_RETURN_CODE 77)
tracklab_script_test(gpu_volume gpu_volume.sh $<TARGET_FILE:check_plane>)
set_tests_properties(gpu_volume PROPERTIES SKIP_RETURN_CODE 77)

# The Python side (loader, figures, plots); skipped (exit 77) without the project's .venv,
# a failure instead under CI (tests/skip.sh).
tracklab_script_test(figure_script figure_script.sh ${TRACKLAB_PYTHON})
set_tests_properties(figure_script PROPERTIES SKIP_RETURN_CODE 77)
tracklab_script_test(figure_compose figure_compose.sh ${TRACKLAB_PYTHON})
set_tests_properties(figure_compose PROPERTIES SKIP_RETURN_CODE 77)
tracklab_script_test(figure_volume figure_volume.sh ${TRACKLAB_PYTHON})
set_tests_properties(figure_volume PROPERTIES SKIP_RETURN_CODE 77)
# The copy links this build's objects of what the toys leave unchanged
# (TRACKLAB_PREBUILT_OBJECTS) where they are plain objects: a sanitized or fuzzing build's
# need their runtime.
set(TOY_PREBUILT_FROM "")
if(NOT TRACKLAB_SANITIZE AND NOT TRACKLAB_FUZZ)
  set(TOY_PREBUILT_FROM ${CMAKE_BINARY_DIR})
endif()
tracklab_script_test(figure_toy_estimator figure_toy_estimator.sh ${TRACKLAB_PYTHON}
                     ${CMAKE_SOURCE_DIR} ${TOY_PREBUILT_FROM})
set_tests_properties(figure_toy_estimator PROPERTIES SKIP_RETURN_CODE 77)
set(PYTHON_GUARD
    "[ -x \"$0\" ] || { echo \"no Python at $0: skipped\"; [ -z \"$CI\" ] || exit 1; exit 77; }; exec \"$0\" \"$@\"")
foreach(suite loader plot)
  add_test(NAME python_${suite}
           COMMAND bash -c "${PYTHON_GUARD}"
                   ${TRACKLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py ${TRACKLAB})
  set_tests_properties(python_${suite} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Independent references in numpy (tests/independent/): what the program computes, derived
# again from the papers, not from the C; every estimator's distribution against its numpy
# implementation, which must also catch a planted 1% bias of its side.
foreach(check power_series_variance estimator_distributions)
  add_test(NAME independent_${check}
           COMMAND bash -c "${PYTHON_GUARD}"
                   ${TRACKLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/independent/${check}.py ${TRACKLAB})
  set_tests_properties(independent_${check} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Installing into a prefix and running the installed program from there.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_BINARY_DIR}
                              ${TRACKLAB_PYTHON})

# The fuzz harnesses (scripts/fuzz runs them), in a clang build with TRACKLAB_FUZZ.
if(TRACKLAB_FUZZ)
  foreach(harness profile options partial)
    add_executable(fuzz_${harness} fuzz/fuzz_${harness}.c)
    target_link_libraries(fuzz_${harness} PRIVATE tracklab_cli)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  endforeach()
  target_sources(fuzz_partial PRIVATE fuzz/tlp_edit.c)
endif()

# Volumes on the host: exact rays, majorant grids, files read through OpenVDB and NanoVDB.
function(tracklab_volume_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE tracklab_volume)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
endfunction()
tracklab_volume_test(test_volume_ray)
tracklab_volume_test(test_majorant_grid)
# Grid lookups on the device and in the host's C build against the host's trilinear values.
tracklab_volume_test(test_grid_device)
add_executable(volume_probe volume_probe.c)
target_link_libraries(volume_probe PRIVATE tracklab_volume)
add_executable(volume_fixtures volume_fixtures.cpp)
target_include_directories(volume_fixtures SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR} ${NANOVDB_INCLUDE_DIR}
                                                          ${BOOST_INCLUDE_DIR})
target_link_libraries(volume_fixtures PRIVATE ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
# Debian's python3-openvdb is built for the system Python, not the project's environment.
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SYSTEM_PYTHON3)
  add_test(NAME volume_files COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/volume_files.py
                                     ${TRACKLAB} $<TARGET_FILE:volume_probe> $<TARGET_FILE:volume_fixtures>)
  set_tests_properties(volume_files PROPERTIES SKIP_RETURN_CODE 77)
  # A volume ray's closed forms against scripts/reference.py on knots computed from the voxels.
  add_test(NAME volume_ray_reference
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/volume_ray_reference.py
                   ${TRACKLAB} $<TARGET_FILE:check_plane> ${PROJECT_SOURCE_DIR}/scripts/reference.py)
  set_tests_properties(volume_ray_reference PROPERTIES SKIP_RETURN_CODE 77)
  # An image run's rays, exact T and closed forms against the same, pixel by pixel.
  add_test(NAME volume_image_reference
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/volume_image_reference.py
                   ${TRACKLAB} $<TARGET_FILE:check_plane> $<TARGET_FILE:volume_fixtures>
                   ${PROJECT_SOURCE_DIR}/scripts/reference.py)
  set_tests_properties(volume_image_reference PROPERTIES SKIP_RETURN_CODE 77)
endif()
# A volume ray as the medium of a render: the exported profile, every estimator, bad input.
tracklab_script_test(volume_ray volume_ray.sh $<TARGET_FILE:check_plane>)
# Image runs of every estimator on a built-in: the statistics, the EXR, bad input.
tracklab_script_test(volume_image volume_image.sh $<TARGET_FILE:check_plane>)
# Grid lookups (--lookup grid): on a .nvdb, image and --ray runs' statistics, bad input.
tracklab_script_test(grid_lookup grid_lookup.sh $<TARGET_FILE:check_plane>
                     $<TARGET_FILE:test_grid_device> $<TARGET_FILE:volume_fixtures>)
# The sweep over estimators, majorant grids and controls of an image.
tracklab_script_test(sweep sweep.sh)

# The longest tests first (ctest --parallel starts the costliest where it has no timings of
# its own yet, as on a fresh clone), so that none of them is left running alone at the end.
# figure_compose and figure_toy_estimator are left to the end: started beside figure_script
# they compile the same kernels into the cold cache at the same time, which costs what the
# packing gains (a fresh clone measured no gain from starting them first).
# The costs are seconds measured on a fresh clone here, the volume tests' too: defined last,
# they ran last, the longest of them alone at the end.
set_tests_properties(figure_script PROPERTIES COST 250)
set_tests_properties(rusticl figure_command install independent_estimator_distributions
                     PROPERTIES COST 15)
foreach(test volume_image_reference volume_ray_reference advise_volume slurm advise volume_image)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES COST 20)
  endif()
endforeach()

# Every test, those defined above included: the build's own PoCL cache (kernels compiled
# once per suite, shared by the tests) and a time limit; and every test but the one that
# compiles the shared kernels into that cache starts after it, in a whole run. An ordering,
# not a fixture: its failure (a kernel that does not build, or LeakSanitizer's tracer
# crashing at its exit in the sanitized suite) fails it alone, not every test, and a run of
# some tests (-R) does not run it.
get_property(all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${all_tests} PROPERTIES ENVIRONMENT "${TEST_ENVIRONMENT}" TIMEOUT 600)
tracklab_script_test(kernel_cache kernel_cache.sh)
set_tests_properties(kernel_cache PROPERTIES ENVIRONMENT "${TEST_ENVIRONMENT}" TIMEOUT 600)
set_tests_properties(${all_tests} PROPERTIES DEPENDS kernel_cache)
