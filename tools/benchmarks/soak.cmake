# soak_facade: thousands of scans through one pcl::SMACPanopticSegmentation, RSS and open
# descriptors recorded as it goes (docs/hardening.md, "Soak").
if(TARGET pcl_smac_facade)
  pcl_smac_benchmark(soak_facade SOURCES soak_facade.cpp LIBS pcl_smac_facade)
  if(TARGET pcl_smac_sim)
    target_link_libraries(soak_facade PRIVATE pcl_smac_sim)
    target_compile_definitions(soak_facade PRIVATE PCL_SMAC_SOAK_HAVE_SIM=1)
  endif()
endif()
