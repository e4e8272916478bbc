file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB avx512_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_avx512.cpp)
if(test_sources)
  rs_add_test(test_simd SOURCES ${test_sources} AVX512_SOURCES ${avx512_sources} LIBS rs_simd)
  # The checks compare a + b * c lane by lane with the scalar expression; contracting one side
  # to an FMA and not the other (GCC's default -ffp-contract=fast) differs in the last bit.
  # FMA itself is checked through fmadd().
  target_compile_options(test_simd PRIVATE -ffp-contract=off)
  target_compile_options(test_simd_avx512 PRIVATE -ffp-contract=off)
endif()
