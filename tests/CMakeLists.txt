find_package(GTest REQUIRED)
include(GoogleTest)
# One GoogleTest executable per library; each folder's *_test.cpp are picked up.
foreach(lib kernel io)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*_test.cpp)
  if(_srcs)
    add_executable(${lib}_tests ${_srcs})
    target_link_libraries(${lib}_tests PRIVATE icetraj::${lib} icetraj::io GTest::gtest_main icetraj_warnings icetraj_opt)
    target_compile_definitions(${lib}_tests PRIVATE
      ICETRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ICETRAJ_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${lib}_tests PROPERTIES ENVIRONMENT OMP_NUM_THREADS=2 DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
