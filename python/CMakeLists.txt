# The Python package `nncd` (pybind11): python/nncd/__init__.py over the
# module _nncd (nncd_module.cpp), laid out as a package in
# <build>/python/nncd so that PYTHONPATH=<build>/python imports it, and
# installed to <prefix>/lib/python3/dist-packages/nncd (Debian's layout).
pybind11_add_module(nncd_python MODULE nncd_module.cpp)
set_target_properties(nncd_python PROPERTIES OUTPUT_NAME _nncd LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/nncd)
target_link_libraries(nncd_python PRIVATE nncd_cli)
nncd_target_defaults(nncd_python)
configure_file(nncd/__init__.py ${PROJECT_BINARY_DIR}/python/nncd/__init__.py COPYONLY)

set(NNCD_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH "Where the Python package is installed (under the prefix)")
install(TARGETS nncd_python LIBRARY DESTINATION ${NNCD_PYTHON_INSTALL_DIR}/nncd)
install(FILES nncd/__init__.py DESTINATION ${NNCD_PYTHON_INSTALL_DIR}/nncd)
