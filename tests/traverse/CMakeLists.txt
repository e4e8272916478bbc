file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(test_sources)
  rs_add_test(test_traverse SOURCES ${test_sources} LIBS rs_traverse rs_traverse_research embree)
endif()

