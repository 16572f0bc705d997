find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(binsynth_tests ${UNIT_SOURCES})
target_link_libraries(binsynth_tests PRIVATE binsynth_core GTest::gtest GTest::gtest_main)
target_compile_definitions(binsynth_tests PRIVATE BINSYNTH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(binsynth_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# CLI integration tests: shell scripts that run the real binary on real files.
set(CLI_ENV "BINSYNTH=$<TARGET_FILE:binsynth>;SRC=${CMAKE_SOURCE_DIR};WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
file(GLOB CLI_TESTS CONFIGURE_DEPENDS integration/*.sh)
foreach(script ${CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${CLI_ENV}" TIMEOUT 900)
endforeach()
