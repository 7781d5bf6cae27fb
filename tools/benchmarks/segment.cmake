# bench_segment: pcl::SMACPanopticSegmentation::segment() itself, the path a user calls, with the
# stage timings of getLastResult() (docs/network.md, "Speed").
if(TARGET pcl_smac_facade AND TARGET pcl_smac_net)
  pcl_smac_benchmark(bench_segment SOURCES bench_segment.cpp LIBS pcl_smac_facade pcl_smac_net)
endif()
