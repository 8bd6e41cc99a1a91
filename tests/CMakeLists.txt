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
add_test(NAME kernel_matches_host_reference
         COMMAND tracklab bench --size 24x24 --samples 4096 --repeat 1)

foreach(profile const ramp_up ramp_down step bump spike hole cos expfall)
  foreach(column "0.25;T25" "0.05;T05")
    list(GET column 0 transmittance)
    list(GET column 1 tag)
    tracklab_script_test(reference_${profile}_${tag} reference_plane.sh
                         $<TARGET_FILE:check_plane> ${profile} ${transmittance}
                         ${CMAKE_CURRENT_SOURCE_DIR}/reference/${profile}_${tag}.csv)
  endforeach()
endforeach()

get_property(all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${all_tests} PROPERTIES ENVIRONMENT "${TEST_ENVIRONMENT}" TIMEOUT 600)
