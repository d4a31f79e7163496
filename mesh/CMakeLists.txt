# icetraj::mesh: mixed-element unstructured meshes, isoparametric interpolation, point location
# (Embree BVH + neighbour walk) and the mesh flowfield. Embree stays PRIVATE (pimpl).
file(GLOB ICETRAJ_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_mesh SHARED ${ICETRAJ_MESH_SOURCES})
add_library(icetraj::mesh ALIAS icetraj_mesh)
icetraj_package_library(icetraj_mesh mesh)  # cmake/package.cmake: SONAME, installed name, flags
target_include_directories(icetraj_mesh PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:${ICETRAJ_INSTALL_INCLUDEDIR}>)
target_link_libraries(icetraj_mesh PUBLIC icetraj::kernel PRIVATE embree icetraj_warnings icetraj_opt)
