# The Python module bounds_check (docs/python.md): the C++ extension bounds_check._core plus the
# pure-Python package, assembled in ${CMAKE_BINARY_DIR}/python/bounds_check so that
# PYTHONPATH=build/python makes `import bounds_check` work without installing anything.
set(fbv_python_dir ${CMAKE_BINARY_DIR}/python/bounds_check)
# NO_EXTRAS: no LTO (the rounding flags of fbv::bounds must reach every interval operation as compiled).
pybind11_add_module(fbv_python_core MODULE NO_EXTRAS core.cc)
set_target_properties(fbv_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${fbv_python_dir})
target_link_libraries(fbv_python_core PRIVATE fbv::reports)

file(GLOB fbv_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bounds_check/*.py)
set(fbv_python_copied "")
foreach(src ${fbv_python_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${fbv_python_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${fbv_python_dir}/${name}
                     DEPENDS ${src})
  list(APPEND fbv_python_copied ${fbv_python_dir}/${name})
endforeach()
add_custom_target(fbv_python ALL DEPENDS fbv_python_core ${fbv_python_copied})

if(FBV_BUILD_TESTS)
  # pytest through ctest (python3-pytest): the module against the CLI's JSON, errors, Ctrl-C.
  add_test(NAME PythonModule
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(PythonModule PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FBV_BOUNDS_CHECK=${CMAKE_BINARY_DIR}/bin/bounds-check;FBV_SOURCE_DIR=${PROJECT_SOURCE_DIR};FBV_BINARY_DIR=${PROJECT_BINARY_DIR}"
    TIMEOUT 900)
  # The notebook-style example runs end to end (plot skipped without matplotlib).
  add_test(NAME PythonExamplePendulum
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/pendulum_lqr.py
                   --out ${CMAKE_BINARY_DIR}/test_output/python
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(PythonExamplePendulum PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python" TIMEOUT 300)
endif()
