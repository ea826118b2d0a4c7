# The Python module `voxel` (pybind11): voxel.open(DIR).render(...), voxel.ingest(DEM, out=...).
# Optional: skipped with a message when pybind11 or Python with numpy is missing. Built for the
# interpreter that has numpy: Debian's /usr/bin/python3 when it exists (a python3 earlier on PATH,
# pyenv's, may have none), else the first python3 found.
if(VOXEL_SANITIZE OR VOXEL_FUZZ)
  # An instrumented module cannot load into the uninstrumented interpreter (the ASan runtime must
  # come first): the sanitizer and fuzz builds check the same code through the C++ suites.
  message(STATUS "python: module skipped in the sanitizer and fuzz builds")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the voxel module and its tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND)
  message(STATUS "python: no Python 3 with numpy and its headers (python3-dev, python3-numpy): module skipped")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "python: pybind11 not found (Debian: pybind11-dev python3-pybind11): module skipped")
  return()
endif()

# NO_EXTRAS: no link-time optimisation (the static libraries are not LTO objects, and an LTO link
# of the module took minutes on the shared machine), no stripping.
pybind11_add_module(voxel_python MODULE NO_EXTRAS
  src/module.cpp
  src/py_dataset.cpp
  src/py_image.cpp
  src/py_ingest.cpp
  src/render_kwargs.cpp)
# `import voxel`: the file is voxel.cpython-*.so (the target name `voxel` is the CLI's).
set_target_properties(voxel_python PROPERTIES OUTPUT_NAME voxel)
target_link_libraries(voxel_python PRIVATE voxel_view_flags voxel_ingest_flags voxel_renderer voxel_ingest
                      voxel_codec Python3::NumPy)
target_compile_definitions(voxel_python PRIVATE VOXEL_VERSION="${PROJECT_VERSION}")

# Site-packages of the install prefix, as the interpreter's sysconfig names it relative to the
# prefix: Debian's scheme posix_local puts prefix /usr/local's at lib/python3.X/dist-packages (on
# sys.path without PYTHONPATH); other prefixes need PYTHONPATH=<prefix>/<this folder>.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c [=[
import os, sysconfig
scheme = sysconfig.get_default_scheme()
if scheme == 'posix_local':  # Debian: {base}/local/lib/pythonX.Y/dist-packages, /usr/local's
    print(os.path.relpath(sysconfig.get_path('platlib', scheme, {'base': '/usr', 'platbase': '/usr'}), '/usr/local'))
else:
    print(os.path.relpath(sysconfig.get_path('platlib', scheme, {'base': '/P', 'platbase': '/P'}), '/P'))
]=]
  OUTPUT_VARIABLE VOXEL_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(VOXEL_PYTHON_INSTALL_DIR "${VOXEL_PYTHON_SITE}" CACHE STRING "site-packages folder, relative to the prefix")
install(TARGETS voxel_python LIBRARY DESTINATION ${VOXEL_PYTHON_INSTALL_DIR} COMPONENT python)
message(STATUS "python: module voxel for ${Python3_EXECUTABLE}, installed to <prefix>/${VOXEL_PYTHON_INSTALL_DIR}")

if(VOXEL_TESTS)
  # pytest with the same interpreter, the module from the build tree; the CLI for the comparisons.
  add_test(NAME python_module_test
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module_test PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:voxel_python>;VOXEL_BINARY=$<TARGET_FILE:voxel>;VOXEL_SOURCE_DIR=${VOXEL_SOURCE_DIR};VOXEL_BUILD_DIR=${CMAKE_BINARY_DIR};VOXEL_PYTHON_INSTALL_DIR=${VOXEL_PYTHON_INSTALL_DIR}")
endif()
