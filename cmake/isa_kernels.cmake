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
