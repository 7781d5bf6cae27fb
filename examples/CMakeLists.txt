# Small programs that show the API (not installed): the drop-in example that the README
# shows, and the screenshot helper of scripts/pcl_viewer_check.sh (needs PCL's visualization
# component). The installed programs on the facade, smac_segment and smac_infer, are tools/.

add_executable(smac_drop_in smac_drop_in.cpp)
target_link_libraries(smac_drop_in PRIVATE pcl_smac::pcl_smac)
pcl_smac_set_warnings(smac_drop_in)

find_package(PCL 1.10 QUIET COMPONENTS common io visualization)
if(PCL_VISUALIZATION_FOUND)
  add_executable(smac_screenshot smac_screenshot.cpp)
  target_link_libraries(smac_screenshot PRIVATE pcl_smac_core pcl_common pcl_io pcl_visualization)
  pcl_smac_set_warnings(smac_screenshot)
endif()
