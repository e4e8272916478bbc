# rs_add_isa_kernels(<target> SOURCES ...)
# Compiles the same kernel sources once per ISA into OBJECT libraries <target>_avx2 and
# <target>_avx512, each with -DRS_ISA=<isa> so the code lands in namespace rs::<isa>
# (Embree's per-ISA namespace trick), and adds them to <target>.
function(rs_add_isa_kernels target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  foreach(isa avx2 avx512)
    set(obj ${target}_${isa})
    add_library(${obj} OBJECT ${ARG_SOURCES})
    # The per-ISA flags come after the baseline -march and override it.
    target_compile_options(${obj} PRIVATE ${RS_ISA_FLAGS_${isa}})
    target_compile_definitions(${obj} PRIVATE RS_ISA=${isa} RS_ISA_${isa}=1)
    target_link_libraries(${obj} PRIVATE ${ARG_LIBS})
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${obj}>)
  endforeach()
endfunction()

# rs_add_avx512_objects(<target> SOURCES ... [LIBS ...])
# The 16-lane parts of a test or benchmark: compiled like the AVX-512 kernels (-DRS_ISA=avx512,
# namespace rs::avx512) into the OBJECT library <target>_avx512, which the baseline-ISA check
# (scripts/check_baseline_isa.sh) leaves out, and linked into <target>. Their functions may run
# only where cpu_supports(Isa::avx512); they must hold no static initializer (one would run at
# start-up on every CPU), so keep globals and TEST registrations in the baseline sources.
function(rs_add_avx512_objects target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(obj ${target}_avx512)
  add_library(${obj} OBJECT ${ARG_SOURCES})
  # GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-W(maybe-)uninitialized noise).
  target_compile_options(${obj} PRIVATE ${RS_ISA_FLAGS_avx512} -Wno-maybe-uninitialized -Wno-uninitialized)
  target_compile_definitions(${obj} PRIVATE RS_ISA=avx512 RS_ISA_avx512=1)
  target_link_libraries(${obj} PRIVATE ${ARG_LIBS})
  get_target_property(dirs ${target} INCLUDE_DIRECTORIES)
  if(dirs)
    target_include_directories(${obj} PRIVATE ${dirs})
  endif()
  get_target_property(defs ${target} COMPILE_DEFINITIONS)
  if(defs)
    target_compile_definitions(${obj} PRIVATE ${defs})
  endif()
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:${obj}>)
endfunction()
