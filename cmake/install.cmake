# cmake --install BUILD --prefix P (issue 17): what a consumer of icetraj needs, at the places of
# GNUInstallDirs (lib/ may be lib/<multiarch> when P is /usr), included at the end of the top
# CMakeLists.txt when every target exists:
#   P/lib/libicetraj_{kernel,mesh,io,capi}.so.*  the libraries (cmake/package.cmake: SONAME, RPATH), and
#                                                libicetraj_fortran with gfortran
#   P/include/icetraj/                           the public headers at their repository paths
#                                                (kernel/batch.hpp, io/case/case.hpp, icetraj.h), the
#                                                Fortran module icetraj.mod; no detail/
#   P/bin/                                       icetraj-batch, -probe, -flowgen, -make-aero-tables, -plot
#   P/share/icetraj/cases/                       the case examples; a case's flowfield.generate makes its
#                                                field beside it, in cases/data/, on first use
#   P/share/doc/icetraj/                         README.md and docs/ (embedding_example.cpp among them)
#   P/lib/cmake/icetraj/                         find_package(icetraj CONFIG): icetraj::kernel, ::mesh, ::io,
#                                                ::capi (and ::fortran)
#   P/lib/pkgconfig/icetraj.pc                   pkg-config icetraj: the C API
# tests/downstream/ installs into a temporary prefix and builds consumers against it (label install).
include(CMakePackageConfigHelpers)

# ---- Libraries and headers --------------------------------------------------------------------------
get_property(_icetraj_libraries GLOBAL PROPERTY ICETRAJ_PACKAGE_LIBRARIES)
install(TARGETS ${_icetraj_libraries} EXPORT icetrajTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Private headers are in detail/ folders; a public header includes no third-party header
# (tests/downstream/check_headers.cmake greps the installed tree and compiles every header).
install(DIRECTORY kernel mesh io DESTINATION ${ICETRAJ_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "detail" EXCLUDE)
install(FILES api/icetraj.h DESTINATION ${ICETRAJ_INSTALL_INCLUDEDIR})
# The C API's C++ layer (api/engine.hpp: the classes the C functions and the Python module call).
if(EXISTS ${PROJECT_SOURCE_DIR}/api/engine.hpp)
  install(FILES api/engine.hpp DESTINATION ${ICETRAJ_INSTALL_INCLUDEDIR}/api)
endif()
# The Fortran module (icetraj.mod, gfortran's format) beside icetraj.h: `use icetraj` with
# -I<prefix>/include/icetraj.
if(TARGET icetraj_fortran)
  get_target_property(_icetraj_mod_dir icetraj_fortran Fortran_MODULE_DIRECTORY)
  install(DIRECTORY ${_icetraj_mod_dir}/ DESTINATION ${ICETRAJ_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.mod")
  target_include_directories(icetraj_fortran INTERFACE $<INSTALL_INTERFACE:${ICETRAJ_INSTALL_INCLUDEDIR}>)
endif()

# ---- Programs -----------------------------------------------------------------------------------------
# icetraj-batch runs icetraj-plot and icetraj-flowgen from its own folder (io::programBeside).
set(_icetraj_programs icetraj-batch icetraj-probe icetraj-make-aero-tables)
if(TARGET icetraj-flowgen)
  list(APPEND _icetraj_programs icetraj-flowgen)
endif()
install(TARGETS ${_icetraj_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS tools/icetraj-plot DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- Case examples and docs -----------------------------------------------------------------------------
# Not cases/data/ (flowfields made on first use, not sources) nor cases/smoke/ (tests, whose meshes
# are in tests/data/).
install(DIRECTORY cases/ DESTINATION ${ICETRAJ_INSTALL_DATADIR}/cases PATTERN data EXCLUDE PATTERN smoke EXCLUDE)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
if(EXISTS ${PROJECT_SOURCE_DIR}/examples)
  install(DIRECTORY examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

# ---- find_package(icetraj CONFIG) -----------------------------------------------------------------------
install(EXPORT icetrajTargets NAMESPACE icetraj:: DESTINATION ${ICETRAJ_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/icetrajConfig.cmake.in ${PROJECT_BINARY_DIR}/icetrajConfig.cmake
                              INSTALL_DESTINATION ${ICETRAJ_INSTALL_CMAKEDIR})
# A request for 0.2 accepts 0.2.x only while the major is 0 (as the SONAME says), then any 1.x for 1.0.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_icetraj_compatibility SameMinorVersion)
else()
  set(_icetraj_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/icetrajConfigVersion.cmake COMPATIBILITY ${_icetraj_compatibility})
install(FILES ${PROJECT_BINARY_DIR}/icetrajConfig.cmake ${PROJECT_BINARY_DIR}/icetrajConfigVersion.cmake
        DESTINATION ${ICETRAJ_INSTALL_CMAKEDIR})

# ---- pkg-config icetraj ----------------------------------------------------------------------------------
# Relocatable: the prefix is found from the .pc file's own folder (${pcfiledir}), so the file is
# right for whatever --prefix cmake --install is given.
file(RELATIVE_PATH ICETRAJ_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" ICETRAJ_PC_TO_PREFIX "${ICETRAJ_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/icetraj.pc.in ${PROJECT_BINARY_DIR}/icetraj.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/icetraj.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
