# The Python module `icetraj` (issue 17, docs/api.md "Python"): icetraj._core, the pybind11
# bindings of the embedding layer (api/engine.hpp), and the package's Python files around it.
#
# Built for Debian's /usr/bin/python3, the interpreter that has numpy and matplotlib: another
# python3 may come first on PATH (a pyenv shim here), and a module built for it would not load in
# Debian's. ICETRAJ_PYTHON names the interpreter; nothing is looked up on PATH.
#
# In the build tree the package is build/python/icetraj (PYTHONPATH=build/python); cmake --install
# puts it in <prefix>/lib/python3/dist-packages for the prefix /usr, and in
# <prefix>/lib/python3.X/dist-packages for any other (Debian's python3 reads
# /usr/local/lib/python3.X/dist-packages).
set(ICETRAJ_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the icetraj module is built for (it needs numpy)")

# Default: on when that interpreter has numpy and pybind11 is installed; off in sanitizer and fuzzing
# builds: a module built with ASan cannot be loaded into an interpreter built without it.
set(_found OFF)
if(EXISTS ${ICETRAJ_PYTHON} AND NOT ICETRAJ_SANITIZE AND NOT ICETRAJ_ENABLE_FUZZERS)
  set(Python_EXECUTABLE ${ICETRAJ_PYTHON})
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  # pybind11's config uses the Python found above (Debian pybind11-dev, python3-pybind11).
  find_package(pybind11 2.6 CONFIG QUIET)
  execute_process(COMMAND ${ICETRAJ_PYTHON} -c "import numpy" RESULT_VARIABLE _numpy OUTPUT_QUIET ERROR_QUIET)
  if(Python_FOUND AND pybind11_FOUND AND _numpy EQUAL 0)
    set(_found ON)
  endif()
endif()
option(ICETRAJ_ENABLE_PYTHON "Build the Python module icetraj (pybind11-dev, python3-dev, python3-numpy)" ${_found})
if(NOT ICETRAJ_ENABLE_PYTHON)
  message(STATUS "icetraj: no Python module (ICETRAJ_ENABLE_PYTHON=OFF)")
  return()
endif()
if(NOT _found)
  message(FATAL_ERROR "ICETRAJ_ENABLE_PYTHON=ON needs ${ICETRAJ_PYTHON} with numpy, its headers (python3-dev) and "
                      "pybind11 (pybind11-dev), and no ICETRAJ_SANITIZE or fuzzing build")
endif()
message(STATUS "icetraj: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")

set(ICETRAJ_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/icetraj)  # the package in the build tree
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(icetraj_python MODULE NO_EXTRAS ${_sources})  # (no LTO, no strip: the engine is in the libraries)
set_target_properties(icetraj_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${ICETRAJ_PYTHON_PACKAGE_DIR})
target_link_libraries(icetraj_python PRIVATE icetraj::capi icetraj::io icetraj_warnings icetraj_opt)

# The package's Python files beside the module: copied at configure time (a changed file makes
# CMake configure again).
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/icetraj/*.py)
foreach(f ${_py_files})
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${ICETRAJ_PYTHON_PACKAGE_DIR}/${_name} COPYONLY)
endforeach()

# Installed: the package where the interpreter finds it, the module finding the libraries in
# <prefix>/lib (three folders up: icetraj, dist-packages, python3[.X]).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_site lib/python3/dist-packages)
else()
  set(_site lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(ICETRAJ_INSTALL_PYTHONDIR ${_site} CACHE STRING "Where cmake --install puts the icetraj package, under the prefix")
file(RELATIVE_PATH _module_to_lib ${CMAKE_INSTALL_PREFIX}/${ICETRAJ_INSTALL_PYTHONDIR}/icetraj
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(icetraj_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_module_to_lib}")
install(TARGETS icetraj_python LIBRARY DESTINATION ${ICETRAJ_INSTALL_PYTHONDIR}/icetraj COMPONENT python)
install(FILES ${_py_files} DESTINATION ${ICETRAJ_INSTALL_PYTHONDIR}/icetraj COMPONENT python)

# Tests (label python): pytest on tests/python/, and the programs of examples/python/.
if(ICETRAJ_ENABLE_TESTS)
  enable_testing()  # (this folder is added before the top CMakeLists.txt enables testing)
  set(_env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} ICETRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
           ICETRAJ_BATCH=$<TARGET_FILE:icetraj-batch> OMP_NUM_THREADS=2 MPLBACKEND=Agg)
  add_test(NAME python_pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME python_example_study
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/inlet_study.py --samples 400 --points 5
                   --png ${CMAKE_CURRENT_BINARY_DIR}/inlet_study.png
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The README's example, from the source folder as the README runs it (it writes nothing).
  add_test(NAME python_quickstart COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/quickstart.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest python_example_study python_quickstart PROPERTIES
                       LABELS python TIMEOUT 300 ENVIRONMENT "${_env}")
  # The installed package: imported from a fresh prefix, finding the libraries by its RPATH.
  add_test(NAME python_installed
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/installed
                   -DPYTHON=${Python_EXECUTABLE} -DSITE=${ICETRAJ_INSTALL_PYTHONDIR}
                   -P ${PROJECT_SOURCE_DIR}/tests/python/run_installed.cmake)
  set_tests_properties(python_installed PROPERTIES LABELS "python;install" TIMEOUT 120)
endif()
