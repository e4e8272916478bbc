# Radiometric reference tests (label `reference`, not `unit`): raystream against Blender Cycles
# renders stored in refs/ and against numerical integrals (README.md here).
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(test_sources)
  rs_add_test(test_reference SOURCES ${test_sources} LIBS rs_integrator rs_image LABELS reference TIMEOUT 600)
  target_compile_definitions(test_reference PRIVATE RS_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
