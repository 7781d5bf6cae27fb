# smac_swap_channels: swaps one input of the real frames for its simulated counterpart and
# scores a model on them, to tell which part of the sim-to-real gap each input holds.
if(TARGET pcl_smac_net AND TARGET pcl_smac_sim)
  pcl_smac_tool(smac_swap_channels SOURCES smac_swap_channels.cpp LIBS pcl_smac_net pcl_smac_sim)
endif()
