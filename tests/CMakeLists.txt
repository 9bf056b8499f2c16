include(GoogleTest)

# Each build tree's tests keep their scratch files in its own tmp/ (TMPDIR), so that the suites of
# two trees run at once on one machine (a clean clone beside a working tree) cannot clobber each
# other's files of the same name. The parallel tests keep the system's: OpenMPI puts its session
# sockets under TMPDIR, and a socket's path is limited to ~100 characters; their scratch
# directories are named after the tree instead (tests/parallel/domain_test.cpp).
set(GRAINBRIDGE_TEST_TMPDIR ${CMAKE_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${GRAINBRIDGE_TEST_TMPDIR})

# One test program per folder of tests/, from every .cpp in it. Tests in a `slow/` subfolder
# go into a second program labelled `slow`, which the default run (ctest -LE slow) leaves out.
# Every test program depends on the grainbridge program, which the end-to-end tests run: building
# a test builds the program, so no test can find it missing.
function(grainbridge_test_folder folder)
  set(libs ${ARGN})
  set(env ENVIRONMENT "TMPDIR=${GRAINBRIDGE_TEST_TMPDIR}")
  if(folder STREQUAL "parallel")
    set(env "")
  endif()
  file(GLOB fast CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  file(GLOB slow CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/slow/*.cpp)
  if(fast)
    add_executable(test_${folder} ${fast})
    target_link_libraries(test_${folder} PRIVATE ${libs} GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${folder} PRIVATE
      GRAINBRIDGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRAINBRIDGE_BINARY="$<TARGET_FILE:grainbridge>")
    grainbridge_warnings(test_${folder})
    add_dependencies(test_${folder} grainbridge)
    gtest_discover_tests(test_${folder} PROPERTIES LABELS "${folder}" ${env} DISCOVERY_TIMEOUT 60)
  endif()
  if(slow)
    add_executable(test_${folder}_slow ${slow})
    target_link_libraries(test_${folder}_slow PRIVATE ${libs} GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${folder}_slow PRIVATE
      GRAINBRIDGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRAINBRIDGE_BINARY="$<TARGET_FILE:grainbridge>")
    grainbridge_warnings(test_${folder}_slow)
    add_dependencies(test_${folder}_slow grainbridge)
    gtest_discover_tests(test_${folder}_slow PROPERTIES LABELS "slow;${folder}" ${env} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

grainbridge_test_folder(common grainbridge_common)
grainbridge_test_folder(dem grainbridge_dem)
grainbridge_test_folder(coarse_grain grainbridge_analysis)  # the fields' shear frames are the analysis'
grainbridge_test_folder(analysis grainbridge_analysis)
grainbridge_test_folder(continuum grainbridge_continuum)
grainbridge_test_folder(coupling grainbridge_app)
grainbridge_test_folder(stability grainbridge_coupling)
grainbridge_test_folder(e2e grainbridge_app)
grainbridge_test_folder(parallel grainbridge_dem)  # runs the program under mpirun -np 2 and 3

# The frozen-force comparison with LIGGGHTS 3.8 (bench/cross_code/README.md): about ten seconds
# where the Debian package liggghts is installed, skipped with a message (exit 77) where not.
add_test(NAME CrossCode.FrozenForcesAgreeWithLiggghts
         COMMAND sh ${PROJECT_SOURCE_DIR}/bench/cross_code/run.sh $<TARGET_FILE:grainbridge> ${CMAKE_BINARY_DIR}/cross_code_run)
set_tests_properties(CrossCode.FrozenForcesAgreeWithLiggghts PROPERTIES SKIP_RETURN_CODE 77 LABELS cross_code)

# The figure script's layer profiles with a case that has no flow depth (Debian's python3 with
# matplotlib and numpy, test dependencies as for the report's figures).
add_test(NAME Figures.LayerProfilesLeaveOutACaseWithoutFlowDepth
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/scripts/paper_figures_test.py)
set_tests_properties(Figures.LayerProfilesLeaveOutACaseWithoutFlowDepth PROPERTIES LABELS coupling)

# The sources match .clang-format (scripts/check_format.sh; clang-format is a test dependency).
add_test(NAME Format.SourcesMatchClangFormat COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(Format.SourcesMatchClangFormat PROPERTIES LABELS common)
