find_package(GTest REQUIRED)
include(GoogleTest)

# Hard test parts (industrial shapes), made by the script at build time: nothing binary in git.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(HARD_PARTS pegs l_bracket t_bracket cup fin ring blind_hole boss)
set(HARD_PART_DIR ${CMAKE_CURRENT_BINARY_DIR}/parts)
set(HARD_PART_FILES)
foreach(part ${HARD_PARTS})
  add_custom_command(OUTPUT ${HARD_PART_DIR}/${part}.ply
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HARD_PART_DIR}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/make_parts.py ${part} ${HARD_PART_DIR}/${part}.ply --binary
    DEPENDS ${CMAKE_SOURCE_DIR}/scripts/make_parts.py VERBATIM)
  list(APPEND HARD_PART_FILES ${HARD_PART_DIR}/${part}.ply)
endforeach()
add_custom_target(hard_parts ALL DEPENDS ${HARD_PART_FILES})

file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(binsynth_tests ${UNIT_SOURCES})
add_dependencies(binsynth_tests hard_parts)
target_link_libraries(binsynth_tests PRIVATE binsynth_core GTest::gtest GTest::gtest_main)
target_compile_definitions(binsynth_tests PRIVATE BINSYNTH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}" BINSYNTH_TEST_PARTS="${HARD_PART_DIR}")
gtest_discover_tests(binsynth_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# CLI integration tests: shell scripts that run the real binary on real files.
set(CLI_ENV "BINSYNTH=$<TARGET_FILE:binsynth>;SRC=${CMAKE_SOURCE_DIR};WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
file(GLOB CLI_TESTS CONFIGURE_DEPENDS integration/*.sh)
foreach(script ${CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${CLI_ENV}" TIMEOUT 900)
endforeach()
# Needs a tmpfs mount (root); 77 = skipped where it cannot mount one.
set_tests_properties(cli.full_disk PROPERTIES SKIP_RETURN_CODE 77)
# 77 = skipped where no chromium is installed (scripts/setup --tests installs it).
set_tests_properties(cli.report PROPERTIES SKIP_RETURN_CODE 77)
# A single-node Slurm from Debian's packages runs a 4-task array (about 20 s here, plus the
# packages' installation on a fresh machine).
add_test(NAME cli.slurm_array COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test_slurm ${CMAKE_BINARY_DIR})
set_tests_properties(cli.slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# Python API tests: pytest (Debian's python3-pytest) on the module in BUILD/python/, one CTest
# entry per file. The torch test skips (77) where python3-torch is missing.
if(BINSYNTH_BUILD_PYTHON)
  file(GLOB PY_TESTS CONFIGURE_DEPENDS python/test_*.py)
  foreach(script ${PY_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/work/pytest_${name} ${script})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 900
      ENVIRONMENT "BINSYNTH=$<TARGET_FILE:binsynth>;SRC=${CMAKE_SOURCE_DIR};PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endforeach()
endif()
