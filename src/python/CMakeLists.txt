# The Python package binsynth, built into BUILD/python/binsynth/: the compiled module _binsynth
# (a thin pybind11 layer over binsynth_core) and the package's Python files, copied as they are.
set(BINSYNTH_PY_DIR ${CMAKE_BINARY_DIR}/python/binsynth)
# NO_EXTRAS: no LTO (a serial link of minutes on 2 cores) and no strip; the library is already optimised.
pybind11_add_module(_binsynth MODULE NO_EXTRAS module.cpp bind_config.cpp bind_generator.cpp bind_pose.cpp)
target_link_libraries(_binsynth PRIVATE binsynth_core)
set_target_properties(_binsynth PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BINSYNTH_PY_DIR})
file(GLOB PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/binsynth/*.py)
set(PY_COPIES)
foreach(f ${PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${BINSYNTH_PY_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${BINSYNTH_PY_DIR}/${name} DEPENDS ${f} VERBATIM)
  list(APPEND PY_COPIES ${BINSYNTH_PY_DIR}/${name})
endforeach()
add_custom_target(binsynth_python ALL DEPENDS ${PY_COPIES} _binsynth)
