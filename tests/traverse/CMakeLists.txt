file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(test_sources)
  rs_add_test(test_traverse SOURCES ${test_sources} LIBS rs_traverse embree)
endif()

# The stream kernels' research switches (README, "Research switches") are read at start-up, so
# each non-default setting runs the stream tests in a process of its own: every path they select
# must still agree with Embree and with the single-ray kernel.
if(test_sources)
  # (not the stats test: how many rays share a node visit is what these switches change)
  set(stream_tests "StreamVsEmbree.*:StreamTraversal.*:Traverse.NearlyCollinear*:Traverse.Grazing*:Traverse.AxisAligned*-StreamTraversal.StatsCountRaysPerNodeVisit")
  add_test(NAME StreamSwitches.LanesCullNoPrefetch COMMAND test_traverse --gtest_filter=${stream_tests})
  set_tests_properties(StreamSwitches.LanesCullNoPrefetch PROPERTIES LABELS unit ENVIRONMENT
    "RS_ORST_LANE_MIN=8;RS_ORST_CULL=1;RS_ORST_VPART=0;RS_ORST_PREFETCH=0;RS_ORST_MIN_RAYS=1;RS_ORST_LEAF_MIN_RAYS=1;RS_DRST_MIN_RAYS=1;RS_DRST_LEAF_MIN_RAYS=1;RS_DRST_PREFETCH=0")
  add_test(NAME StreamSwitches.LanesWithoutFrustumPerRayLeaves COMMAND test_traverse --gtest_filter=${stream_tests})
  set_tests_properties(StreamSwitches.LanesWithoutFrustumPerRayLeaves PROPERTIES LABELS unit ENVIRONMENT
    "RS_ORST_LANE_MIN=1;RS_ORST_FRUSTUM=0;RS_ORST_MIN_RAYS=64;RS_ORST_LEAF_MIN_RAYS=100000;RS_DRST_MIN_RAYS=64;RS_DRST_LEAF_MIN_RAYS=100000")
endif()
