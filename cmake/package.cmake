# The libraries of the installed package (issue 17): shared, versioned, relocatable. Included from
# the top CMakeLists.txt before the libraries; cmake/install.cmake, at its end, installs them.
#
#   libicetraj_kernel.so -> libicetraj_kernel.so.0.2 -> libicetraj_kernel.so.0.2.0 (also mesh, io, capi)
#
# SONAME: while the major version is 0, every minor release may change the C++ ABI (class layouts,
# inline code), so the SONAME carries major.minor (0.2); from 1.0 on it is the major alone.
include(GNUInstallDirs)
set(ICETRAJ_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/icetraj)  # #include "kernel/batch.hpp"
set(ICETRAJ_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/icetraj)
set(ICETRAJ_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/icetraj)          # the case examples
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(ICETRAJ_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(ICETRAJ_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

# A library without a type (the C API's, its Fortran module's) is shared too; flowgen, which one
# program links, says STATIC.
set(BUILD_SHARED_LIBS ON)

# Installed programs find the libraries by a path relative to themselves, so the prefix can move
# (cmake --install --prefix P, a copy of P elsewhere); the build tree's programs keep CMake's
# absolute build paths.
file(RELATIVE_PATH _icetraj_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_icetraj_bin_to_lib}")

# -fno-semantic-interposition: in a shared library's code, GCC otherwise assumes that any exported
# function may be replaced at load time (LD_PRELOAD) and neither inlines nor calls it directly from
# its own translation unit; nobody replaces icetraj's functions, so they are compiled as in a
# program. (In icetraj_opt: on a program's code it changes nothing.)
target_compile_options(icetraj_opt INTERFACE -fno-semantic-interposition)

# icetraj_package_library(TARGET NAME): TARGET is the installed library icetraj::NAME. Its calls to
# its own functions in other translation units bind inside it (-Bsymbolic-functions: no PLT
# jump), and an installed copy finds the libraries it needs beside itself ($ORIGIN).
function(icetraj_package_library target name)
  set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${ICETRAJ_SOVERSION}
                                             EXPORT_NAME ${name} INSTALL_RPATH "$ORIGIN")
  target_link_options(${target} PRIVATE -Wl,-Bsymbolic-functions)
  # Every symbol a library uses must be in it or in a library it links (a missing dependency fails
  # here, not in a consumer). Not with the sanitizers: clang links their runtime into programs only.
  if(NOT ICETRAJ_SANITIZE AND NOT ICETRAJ_ENABLE_FUZZERS)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  set_property(GLOBAL APPEND PROPERTY ICETRAJ_PACKAGE_LIBRARIES ${target})
endfunction()
