# The LiDAR scene simulator's tools: the dataset writer and the realism report.
if(TARGET pcl_smac_sim)
  pcl_smac_tool(smac_simulate SOURCES smac_simulate.cpp LIBS pcl_smac_sim)
  pcl_smac_tool(smac_sim_report SOURCES smac_sim_report.cpp LIBS pcl_smac_sim)
endif()
if(TARGET pcl_smac_sim)
  pcl_smac_tool(smac_fit_sensor SOURCES smac_fit_sensor.cpp LIBS pcl_smac_sim)
endif()
