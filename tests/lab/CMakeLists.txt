file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(test_sources)
  # oracle_compare.h (tests/traverse) names every kernel variant; it brings the Embree oracle
  rs_add_test(test_lab SOURCES ${test_sources} LIBS rs_lab rs_traverse_research embree)
  add_dependencies(test_lab raystream)  # the compare-kernels test runs the built binary
endif()
