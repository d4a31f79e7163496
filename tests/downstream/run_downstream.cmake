# The installed package as its consumers meet it (ctest install_downstream, label install):
#   cmake -DBUILD=<icetraj build> -DWORK=<scratch folder> -DVERSION=<x.y.z> -DCXX=<c++> -DCC=<cc>
#         [-DLAUNCHER=ccache] [-DSANITIZE=address,undefined] -P tests/downstream/run_downstream.cmake
# 1. cmake --install BUILD into WORK/install, then moved to WORK/prefix: everything below uses the
#    moved copy, so a path of the build, the source tree or the first prefix left in a program, a
#    library, icetrajConfig.cmake or icetraj.pc fails it.
# 2. The installed headers: no detail/ folder, no include of a third-party or uninstalled header.
# 3. This folder's CMakeLists.txt against the prefix (find_package(icetraj CONFIG REQUIRED)): the
#    installed docs' embedding_example.cpp (run: it checks its own result), every header in one
#    translation unit, the C host consumer.c, and with gfortran the installed examples/fortran.
# 4. consumer.c, and the installed examples/c/host_solver.c, built with
#    `cc $(pkg-config --cflags --libs icetraj)` alone, and run.
# 5. The installed icetraj-batch on an installed case, from a folder outside the source tree: it
#    finds its libraries and icetraj-plot beside itself, and the plots are drawn.
# Nothing of icetraj is rebuilt: a few seconds.
cmake_minimum_required(VERSION 3.21)
foreach(v BUILD WORK VERSION CXX CC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_downstream.cmake: -D${v}=... is required")
  endif()
endforeach()
set(P ${WORK}/prefix)
set(_flags "")  # a sanitized icetraj needs sanitized consumers (the runtime must load first)
if(SANITIZE)
  set(_flags "-fsanitize=${SANITIZE}")
endif()

# run(what COMMAND... [OUTPUT var]): the command must exit 0; its output is kept in var.
function(run what)
  cmake_parse_arguments(R "" "OUTPUT;WORKING_DIRECTORY" "COMMAND" ${ARGN})
  if(NOT R_WORKING_DIRECTORY)
    set(R_WORKING_DIRECTORY ${WORK})
  endif()
  execute_process(COMMAND ${R_COMMAND} WORKING_DIRECTORY ${R_WORKING_DIRECTORY}
                  OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    list(JOIN R_COMMAND " " _cmd)
    message(FATAL_ERROR "${what} failed (${_rc}): ${_cmd}\n${_out}")
  endif()
  if(R_OUTPUT)
    set(${R_OUTPUT} "${_out}" PARENT_SCOPE)
  endif()
endfunction()

function(install_moved_prefix)
  file(REMOVE_RECURSE ${WORK})
  file(MAKE_DIRECTORY ${WORK})
  run("cmake --install" COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/install)
  file(RENAME ${WORK}/install ${P})
  # GNUInstallDirs: lib/ or lib/<multiarch>; the .pc file tells where pkgconfig went.
  file(GLOB_RECURSE _pc ${P}/*/icetraj.pc)
  if(NOT _pc)
    message(FATAL_ERROR "no icetraj.pc under ${P}")
  endif()
  get_filename_component(_pcdir ${_pc} DIRECTORY)
  set(PKGCONFIG_DIR ${_pcdir} PARENT_SCOPE)
endfunction()

function(check_installed_headers)
  set(inc ${P}/include/icetraj)
  file(GLOB_RECURSE _detail LIST_DIRECTORIES true RELATIVE ${inc} ${inc}/*)
  list(FILTER _detail INCLUDE REGEX "(^|/)detail(/|$)")
  if(_detail)
    message(FATAL_ERROR "private headers installed: ${_detail}")
  endif()
  file(GLOB_RECURSE _headers RELATIVE ${inc} ${inc}/*)
  if(NOT "kernel/batch.hpp" IN_LIST _headers OR NOT "icetraj.h" IN_LIST _headers)
    message(FATAL_ERROR "${inc} lacks kernel/batch.hpp or icetraj.h: ${_headers}")
  endif()
  # A consumer compiles with only what it links: no third-party header (nor Eigen or OpenMP, which
  # icetrajConfig.cmake does not ask for) behind a public one.
  set(_foreign "(embree[0-9]*/|yaml-cpp/|gmsh|cgnslib|hdf5|mpi\\.h|mpi\\+\\+|nlohmann/|Eigen/|omp\\.h|cholmod|zlib\\.h|lz4|lzma\\.h|CLI/|Random123/)")
  foreach(h IN LISTS _headers)
    file(STRINGS ${inc}/${h} _includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS _includes)
      if(line MATCHES "[<\"]${_foreign}")
        message(FATAL_ERROR "${inc}/${h} includes a third-party header: ${line}")
      endif()
      if(line MATCHES "\"([^\"]+)\"")  # (CMAKE_MATCH_1 is set once this if has run)
        if(NOT EXISTS ${inc}/${CMAKE_MATCH_1})
          message(FATAL_ERROR "${inc}/${h} includes \"${CMAKE_MATCH_1}\", which is not installed")
        endif()
      endif()
    endforeach()
  endforeach()
  list(LENGTH _headers n)
  message(STATUS "installed headers: ${n}, none private or third-party")
endfunction()

function(build_with_find_package)
  set(B ${WORK}/consumer)
  set(_launcher "")
  if(LAUNCHER)
    set(_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
  endif()
  run("configuring tests/downstream" COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${B}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${P} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${CC}
      ${_launcher} "-DCMAKE_CXX_FLAGS=${_flags}" "-DCMAKE_C_FLAGS=${_flags}" "-DCMAKE_Fortran_FLAGS=${_flags}"
      -DICETRAJ_EXPECTED_VERSION=${VERSION} -DEMBEDDING_EXAMPLE=${P}/share/doc/icetraj/embedding_example.cpp
      -DFORTRAN_EXAMPLE=${P}/share/doc/icetraj/examples/fortran/host_solver.f90)
  run("building tests/downstream" COMMAND ${CMAKE_COMMAND} --build ${B} -j2)
  run("the embedding example" COMMAND ${B}/embedding_example OUTPUT out)
  if(NOT out MATCHES "^crossed after [0-9]+ steps")
    message(FATAL_ERROR "the embedding example printed:\n${out}")
  endif()
  run("the C host (find_package)" COMMAND ${B}/consumer_c ${VERSION})
  message(STATUS "find_package(icetraj ${VERSION} CONFIG): ${out}")
  if(EXISTS ${B}/host_solver_fortran)
    if(SANITIZE MATCHES "address")
      # libgfortran copies a format string (no NUL) with strndup, which ASan's strict_string_checks
      # reports in its interceptor: libgfortran's, as tests/capi/CMakeLists.txt says; the rest stays on.
      set(_asan "$ENV{ASAN_OPTIONS}")
      set(ENV{ASAN_OPTIONS} "abort_on_error=1:detect_leaks=1:strict_string_checks=0")
    endif()
    run("the Fortran example (find_package)" COMMAND ${B}/host_solver_fortran OUTPUT out)
    if(DEFINED _asan)
      set(ENV{ASAN_OPTIONS} "${_asan}")
    endif()
    string(STRIP "${out}" out)
    string(REGEX MATCH "[^\n]*$" last "${out}")
    message(STATUS "find_package(icetraj ${VERSION} CONFIG): examples/fortran: ${last}")
  endif()
endfunction()

# cc_with_pkg_config(NAME SOURCE ARGS...): SOURCE built with `cc $(pkg-config --cflags --libs icetraj)`
# alone, then run with ARGS.
function(cc_with_pkg_config name source)
  separate_arguments(flags UNIX_COMMAND "${PKG_FLAGS} ${_flags}")
  run("cc ${source} $(pkg-config --cflags --libs icetraj)"
      COMMAND ${CC} -std=c99 -Wall -Wextra -pedantic -Werror ${source} ${flags} -lm -o ${WORK}/${name})
  # pkg-config gives -L, not a run path: the host finds the library as the loader does.
  get_filename_component(libdir ${PKGCONFIG_DIR} DIRECTORY)
  set(ENV{LD_LIBRARY_PATH} ${libdir})
  run("${name} (pkg-config)" COMMAND ${WORK}/${name} ${ARGN} OUTPUT out)
  unset(ENV{LD_LIBRARY_PATH})
  string(STRIP "${out}" out)
  string(REGEX MATCH "[^\n]*$" last "${out}")
  message(STATUS "pkg-config icetraj: ${name}: ${last}")
endfunction()

function(build_with_pkg_config)
  find_program(PKG_CONFIG NAMES pkg-config pkgconf REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${PKGCONFIG_DIR})
  run("pkg-config icetraj" COMMAND ${PKG_CONFIG} --cflags --libs icetraj OUTPUT PKG_FLAGS)
  run("pkg-config --modversion" COMMAND ${PKG_CONFIG} --modversion icetraj OUTPUT modversion)
  string(STRIP "${modversion}" modversion)
  if(NOT modversion STREQUAL VERSION)
    message(FATAL_ERROR "pkg-config icetraj says version ${modversion}, not ${VERSION}")
  endif()
  cc_with_pkg_config(consumer_pkgconfig ${CMAKE_CURRENT_LIST_DIR}/consumer.c ${VERSION})
  # The C API's own example (examples/c), as the docs install it.
  set(example ${P}/share/doc/icetraj/examples/c/host_solver.c)
  if(EXISTS ${example})
    cc_with_pkg_config(host_solver_pkgconfig ${example})
  endif()
endfunction()

function(run_installed_programs)
  # Each program starts from the prefix (icetraj-plot: /usr/bin/python3 with matplotlib).
  file(GLOB _programs ${P}/bin/*)
  foreach(exe IN LISTS _programs)
    get_filename_component(name ${exe} NAME)
    run("${name} --help" COMMAND ${exe} --help OUTPUT out)
    if(NOT out MATCHES "${name}|[Uu]sage")
      message(FATAL_ERROR "${exe} --help printed ${out}")
    endif()
  endforeach()
  # A case of the installed examples, its outputs in WORK/run: the plots prove icetraj-plot was found.
  run("icetraj-batch from the prefix" COMMAND ${P}/bin/icetraj-batch ${P}/share/icetraj/cases/uniform_2d_square.yaml
      --out ${WORK}/run OUTPUT out)
  if(out MATCHES "warning|error")
    message(FATAL_ERROR "icetraj-batch from the prefix warned:\n${out}")
  endif()
  file(GLOB _plots ${WORK}/run/plots/*.png)
  if(NOT EXISTS ${WORK}/run/samples.csv OR NOT _plots)
    message(FATAL_ERROR "icetraj-batch from the prefix left no samples.csv or no plots in ${WORK}/run:\n${out}")
  endif()
  list(LENGTH _programs n)
  message(STATUS "${n} installed programs run; a case from ${P}/share/icetraj/cases ran and was plotted")
endfunction()

install_moved_prefix()
check_installed_headers()
build_with_find_package()
build_with_pkg_config()
run_installed_programs()
