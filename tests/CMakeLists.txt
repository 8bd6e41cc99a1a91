# The test suite: unit tests in C, command-line tests in bash, and statistical comparisons of
# rendered planes with the analytic references in tests/reference/ (scripts/reference.py).
# Everything runs on the default OpenCL device (PoCL's CPU device where there is no GPU).

set(TRACKLAB $<TARGET_FILE:tracklab>)
set(TEST_ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/pocl-cache)

function(tracklab_unit_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE tracklab_core)
  add_test(NAME ${name} COMMAND ${name} ${CMAKE_CURRENT_BINARY_DIR}/${name}.out)
endfunction()

tracklab_unit_test(test_analytic)
tracklab_unit_test(test_layout)
tracklab_unit_test(test_exr_writer)
tracklab_unit_test(test_png_preview)
tracklab_unit_test(test_philox_lanes)
tracklab_unit_test(test_philox_device)
add_executable(test_exr_matches_csv test_exr_matches_csv.c csv_table.c)
target_link_libraries(test_exr_matches_csv PRIVATE tracklab_core)

add_executable(check_plane check_plane.c csv_table.c)
target_link_libraries(check_plane PRIVATE m)

function(tracklab_script_test name script)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${TRACKLAB} ${ARGN})
endfunction()

tracklab_script_test(cli_errors cli_errors.sh)
tracklab_script_test(profile_reader profile_reader.sh)
tracklab_script_test(batch_independence batch_independence.sh)
tracklab_script_test(interruption interruption.sh)
tracklab_script_test(exr_matches_csv exr_matches_csv.sh $<TARGET_FILE:test_exr_matches_csv>)
tracklab_script_test(csv_profile_matches_builtin csv_profile.sh $<TARGET_FILE:check_plane>
                     ${CMAKE_CURRENT_SOURCE_DIR}/reference/bump_T25.csv)
# The scalar C reference and every kernel variant count the same lookups and agree.
foreach(variant "lanes;16;tracking" "lanes;16;poisson" "simple;0;tracking" "lanes1;1;poisson")
  list(GET variant 0 name)
  list(GET variant 1 lanes)
  list(GET variant 2 sampling)
  add_test(NAME kernel_matches_host_${name}_${sampling}
           COMMAND tracklab bench --size 24x24 --samples 4096 --repeat 1 --lanes ${lanes}
                   --sampling ${sampling})
endforeach()

# Every kernel variant against the closed forms, on a smooth and a heavy-tailed profile.
foreach(variant "poisson;--sampling;poisson" "simple;--lanes;0" "lanes4_poisson;--lanes;4;--sampling;poisson"
                "lanes1;--lanes;1")
  list(POP_FRONT variant name)
  foreach(profile bump spike)
    tracklab_script_test(reference_${profile}_T05_${name} reference_plane.sh
                         $<TARGET_FILE:check_plane> ${profile} 0.05
                         ${CMAKE_CURRENT_SOURCE_DIR}/reference/${profile}_T05.csv ${variant})
  endforeach()
endforeach()

foreach(profile const ramp_up ramp_down step bump spike hole cos expfall)
  foreach(column "0.25;T25" "0.05;T05")
    list(GET column 0 transmittance)
    list(GET column 1 tag)
    tracklab_script_test(reference_${profile}_${tag} reference_plane.sh
                         $<TARGET_FILE:check_plane> ${profile} ${transmittance}
                         ${CMAKE_CURRENT_SOURCE_DIR}/reference/${profile}_${tag}.csv)
  endforeach()
endforeach()

tracklab_script_test(gpu_reference gpu_reference.sh $<TARGET_FILE:check_plane>
                     ${CMAKE_CURRENT_SOURCE_DIR}/reference/spike_T05.csv)
set_tests_properties(gpu_reference PROPERTIES SKIP_RETURN_CODE 77)

# scripts/plot_figures.py on a small plane set; skipped (exit 77) without the project's .venv.
set(TRACKLAB_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with numpy and matplotlib for scripts/plot_figures.py")
tracklab_script_test(figure_script figure_script.sh ${TRACKLAB_PYTHON})
set_tests_properties(figure_script PROPERTIES SKIP_RETURN_CODE 77)

get_property(all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${all_tests} PROPERTIES ENVIRONMENT "${TEST_ENVIRONMENT}" TIMEOUT 600)
