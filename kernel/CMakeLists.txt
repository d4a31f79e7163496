# icetraj::kernel: SoA batch, RK4, 3/4/6-DOF right-hand sides, aerodynamics, mass properties.
# Depends on Eigen and OpenMP only: no files, no YAML, no Embree here.
file(GLOB ICETRAJ_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_kernel ${ICETRAJ_KERNEL_SOURCES})
add_library(icetraj::kernel ALIAS icetraj_kernel)
target_include_directories(icetraj_kernel PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(icetraj_kernel PUBLIC cxx_std_20)
target_link_libraries(icetraj_kernel PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE icetraj_warnings icetraj_opt)
target_compile_definitions(icetraj_kernel PUBLIC ICETRAJ_VERSION="${PROJECT_VERSION}")
