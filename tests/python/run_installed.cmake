# ctest python_installed: the module as cmake --install leaves it. Installs the build (BUILD) into a
# fresh prefix (PREFIX), then imports icetraj from there with the interpreter it was built for
# (PYTHON) in a folder outside both trees, and runs a small campaign of an installed case: the
# module must find the installed libraries by its RPATH alone.
#   cmake -DBUILD=... -DPREFIX=... -DPYTHON=... -DSITE=lib/python3.11/dist-packages -P run_installed.cmake
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD} --prefix ${PREFIX} failed (${rc})")
endif()
set(script [=[
import pathlib, sys, icetraj
prefix = pathlib.Path(sys.argv[1]).resolve()
assert pathlib.Path(icetraj.__file__).resolve().is_relative_to(prefix), icetraj.__file__
case = icetraj.load_case(prefix / "share/icetraj/cases/uniform_2d_square_mc.yaml")
case["monte_carlo.samples"] = 300
r = icetraj.run(case)
print("installed icetraj", icetraj.__version__, "P(inlet) =", r.probability("engine_inlet")[0])
]=])
file(MAKE_DIRECTORY ${PREFIX}/work)
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE} LD_LIBRARY_PATH= ${PYTHON} -c "${script}" ${PREFIX}
                WORKING_DIRECTORY ${PREFIX}/work RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed module failed (${rc})")
endif()
