find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: every tests/unit/*.cpp goes into one executable, each test labelled "unit".
file(GLOB ISPH_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(isph_unit_tests ${ISPH_UNIT_TESTS})
target_link_libraries(isph_unit_tests PRIVATE isph::isph GTest::gtest_main PkgConfig::CAIRO GIF::GIF isph_warnings)
target_compile_definitions(isph_unit_tests PRIVATE
  ISPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isph_unit_tests PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS unit DISCOVERY_TIMEOUT 60)

# The time loop allocates nothing once settled: its own executable, because it replaces the
# global operator new to count allocations.
add_executable(isph_allocation_tests allocation/test_time_loop_allocation.cpp)
target_link_libraries(isph_allocation_tests PRIVATE isph::isph GTest::gtest_main isph_warnings)
gtest_discover_tests(isph_allocation_tests PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS unit DISCOVERY_TIMEOUT 60)

# Case tests: short runs of whole cases against exact or published answers.
file(GLOB ISPH_CASE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*.cpp)
if(ISPH_CASE_TESTS)
  add_executable(isph_case_tests ${ISPH_CASE_TESTS})
  target_link_libraries(isph_case_tests PRIVATE isph::isph GTest::gtest_main isph_warnings)
  target_compile_definitions(isph_case_tests PRIVATE
    ISPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(isph_case_tests TEST_FILTER "-Long*" PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS case DISCOVERY_TIMEOUT 60)
  # Suites named Long*: minutes of machine time, in the label `long` outside the default
  # test run (`ctest -L long`; docs/development.md).
  gtest_discover_tests(isph_case_tests TEST_FILTER "Long*" PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS long DISCOVERY_TIMEOUT 60)
endif()

# The command-line tool end to end: exit codes and messages for bad input.
add_test(NAME cli.bad_input COMMAND ${CMAKE_COMMAND}
  -DISPH=$<TARGET_FILE:isph_cli> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
set_tests_properties(cli.bad_input PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli)

# The rheology's keys: shown, read back, and refused by name.
add_test(NAME cli.rheology COMMAND ${CMAKE_COMMAND}
  -DISPH=$<TARGET_FILE:isph_cli> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/rheology_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_rheology.cmake)
set_tests_properties(cli.rheology PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli)

# The polypropylene melt case: a short run converges and draws the viscosity pictures.
add_test(NAME cli.melt COMMAND ${CMAKE_COMMAND}
  -DISPH=$<TARGET_FILE:isph_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/melt_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_melt.cmake)
set_tests_properties(cli.melt PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli TIMEOUT 300)

add_test(NAME cli.signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_signal.sh $<TARGET_FILE:isph_cli>
  ${CMAKE_CURRENT_BINARY_DIR}/signal_work)
set_tests_properties(cli.signals PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli TIMEOUT 120)

add_test(NAME cli.kill COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_kill.sh $<TARGET_FILE:isph_cli>
  ${CMAKE_CURRENT_BINARY_DIR}/kill_work)
set_tests_properties(cli.kill PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli TIMEOUT 120)

# A damaged checkpoint is refused (exit 2) leaving the folder as it was; one run per output
# folder (exit 3 for a second one); a killed run's folder is free again.
add_test(NAME cli.integrity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_integrity.sh $<TARGET_FILE:isph_cli>
  ${CMAKE_CURRENT_BINARY_DIR}/integrity_work)
set_tests_properties(cli.integrity PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli TIMEOUT 120)

# The paper's section 6 at coarse spacing: the seven runs of `isph reproduce` once (one
# process, so the runs are shared by its tests) and the directions of the paper's figures.
add_executable(isph_paper_tests paper/test_paper.cpp)
target_link_libraries(isph_paper_tests PRIVATE isph::isph GTest::gtest_main isph_warnings)
target_compile_definitions(isph_paper_tests PRIVATE ISPH_PAPER_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/paper_coarse")
add_test(NAME paper.coarse COMMAND isph_paper_tests)
# The longest test: a high COST makes ctest start it first, so that a fresh build's run
# (which has no timings of earlier runs) does the rest beside it.
set_tests_properties(paper.coarse PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS paper TIMEOUT 900 COST 10000)

# Validation: every isph validate case at its test resolution against its reference
# (label `validation`; the test resolutions keep it short, docs/validation.md).
file(GLOB ISPH_VALIDATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation_suite/*.cpp)
add_executable(isph_validation_tests ${ISPH_VALIDATION_TESTS})
target_link_libraries(isph_validation_tests PRIVATE isph::isph GTest::gtest_main isph_warnings)
target_compile_definitions(isph_validation_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isph_validation_tests TEST_FILTER "-Long*" PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS validation
  DISCOVERY_TIMEOUT 60)
# The validation cases that take minutes at their test resolution: label `long`, which
# the default test run leaves out (`ctest -L long` runs them; docs/development.md).
gtest_discover_tests(isph_validation_tests TEST_FILTER "Long*" PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS long
  DISCOVERY_TIMEOUT 60)

# isph validate refuses an unknown case name with exit code 2 before running anything.
add_test(NAME cli.validate_unknown_case COMMAND bash -c
  "\"$0\" validate no-such-case --out \"$1\" 2> \"$1.err\"; rc=$?; grep -q 'known: hydrostatic' \"$1.err\" && test $rc -eq 2"
  $<TARGET_FILE:isph_cli> ${CMAKE_CURRENT_BINARY_DIR}/validate_unknown)
set_tests_properties(cli.validate_unknown_case PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli)

# Behaviour unchanged, bit for bit: state hashes of eleven short runs against the recorded ones.
add_executable(isph_regression_tests regression/test_bit_identical.cpp)
target_link_libraries(isph_regression_tests PRIVATE isph::isph GTest::gtest_main isph_warnings)
gtest_discover_tests(isph_regression_tests PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS case DISCOVERY_TIMEOUT 60)

# `cmake --install` into a scratch prefix, and a project outside isph that finds the
# installed package (find_package(isph)), links the case layer and advances a case a step.
# The consumer is compiled as this build is (a sanitizer build's flags included).
add_test(NAME cli.install COMMAND ${CMAKE_COMMAND}
  -DBUILD=${PROJECT_BINARY_DIR} -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_work -DCXX=${CMAKE_CXX_COMPILER}
  -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} "-DFLAGS=${CMAKE_CXX_FLAGS}"
  "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.cmake)
set_tests_properties(cli.install PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli TIMEOUT 300)
