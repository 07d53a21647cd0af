# Unit tests: every tests/test_*.c is one program and one ctest test.
# End-to-end tests: every tests/e2e_*.sh is run with the pmm binary and the
# source tree as arguments; each sources tests/e2e-lib.sh (its set-up, check
# counters and summary; no test itself, so its name stays outside the glob). Bad-input cases: every folder testdata/bad/<case>/
# is one test run by tests/bad_input.sh (see testdata/bad/README.md).
file(GLOB PMM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${PMM_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PMM_PRIVATE_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE pmm)
  target_compile_definitions(${name} PRIVATE PMM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

# Under the sanitizers the coverage test of the uncertainty runs 10 of its
# 200 repeats (its statistic is judged in the normal build; the sanitizers
# need the code paths, not the 200: about 9 minutes under TSan otherwise).
if(TARGET test_uncertainty_coverage AND (PMM_SANITIZE OR PMM_SANITIZE_THREAD))
  target_compile_definitions(test_uncertainty_coverage PRIVATE PMM_COVERAGE_REPEATS=10)
endif()

# test_chaos fails the N-th allocation of libpmm: its calls are wrapped.
if(TARGET test_chaos)
  target_link_options(test_chaos PRIVATE
    -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=strdup,--wrap=fopen,--wrap=fdopen)
endif()

# tests/e2e_synth_race.sh preloads this shim into one pmm synth to force a
# race of two synths into one folder (tests/synth_race_shim.c).
add_library(pmm_synth_race_shim MODULE synth_race_shim.c)
target_link_libraries(pmm_synth_race_shim PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(pmm-cli pmm_synth_race_shim)

file(GLOB PMM_E2E_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e_*.sh)
foreach(script ${PMM_E2E_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND sh ${script} $<TARGET_FILE:pmm-cli> ${CMAKE_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

file(GLOB PMM_BAD_CASES LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/testdata/bad/*)
foreach(dir ${PMM_BAD_CASES})
  if(IS_DIRECTORY ${dir})
    get_filename_component(name ${dir} NAME)
    add_test(NAME bad_${name} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh
      $<TARGET_FILE:pmm-cli> ${dir})
  endif()
endforeach()

# The shared library exports only its API; the install works for an outside
# program through pkg-config and find_package (tests/install.sh).
add_test(NAME symbols COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/symbols.sh $<TARGET_FILE:pmm_shared>
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/include)
add_test(NAME install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
  ${CMAKE_COMMAND})

# The simman-like campaign (testdata/simman-like/README.md) is written by a
# program over libpmm's public API; simman_data regenerates it and compares
# every file byte for byte with the shipped one.
add_executable(gen_simman gen_simman.c)
target_include_directories(gen_simman PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gen_simman PRIVATE pmm)
add_test(NAME simman_data COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/simman_data.sh
  $<TARGET_FILE:gen_simman> ${CMAKE_SOURCE_DIR})

# Each lib/<module>/ includes only the headers of the modules it may use
# (tests/includes.map, the directions of docs/architecture.md).
add_test(NAME includes COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/includes.sh ${CMAKE_SOURCE_DIR})
