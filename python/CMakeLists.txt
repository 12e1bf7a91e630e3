# The Python module `ncsmac` (docs/python.md): the compiled part `_ncsmac` and the package
# around it, laid out in the build tree as ${PROJECT_BINARY_DIR}/python/ncsmac so that
# PYTHONPATH=build/release/python imports it; `cmake --install` puts it in Python's
# platform-specific site directory (or NCSMAC_PYTHON_INSTALL_DIR).
# Python3 and pybind11 are found by the top-level CMakeLists.txt.

pybind11_add_module(_ncsmac MODULE NO_EXTRAS
  src/module.cpp src/bind_inspect.cpp src/bind_run.cpp src/bind_bound.cpp src/python_policy.cpp)
target_link_libraries(_ncsmac PRIVATE ncsmac_experiment)
target_include_directories(_ncsmac PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/include)
add_dependencies(_ncsmac ncsmac_version_header)
ncsmac_warnings(_ncsmac)
set(package_dir ${PROJECT_BINARY_DIR}/python/ncsmac)
set_target_properties(_ncsmac PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
configure_file(ncsmac/__init__.py ${package_dir}/__init__.py COPYONLY)

set(NCSMAC_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH "Where cmake --install puts the ncsmac package")
install(TARGETS _ncsmac LIBRARY DESTINATION ${NCSMAC_PYTHON_INSTALL_DIR}/ncsmac)
install(FILES ncsmac/__init__.py DESTINATION ${NCSMAC_PYTHON_INSTALL_DIR}/ncsmac)
