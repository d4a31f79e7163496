# icetraj::mesh: mixed-element unstructured meshes, isoparametric interpolation, point location
# (Embree BVH + neighbour walk) and the mesh flowfield. Embree stays PRIVATE (pimpl).
file(GLOB ICETRAJ_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_mesh ${ICETRAJ_MESH_SOURCES})
add_library(icetraj::mesh ALIAS icetraj_mesh)
target_include_directories(icetraj_mesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(icetraj_mesh PUBLIC icetraj::kernel PRIVATE embree icetraj_warnings icetraj_opt)
