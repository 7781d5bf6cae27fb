# Command-line tools. Each tool is one .cpp; tools/common holds what they share (entry
# point with error handling, option parsing with --help, progress bar). Every tool is listed
# here, with the libraries it needs; the network and simulator tools exist in builds that
# have those libraries (PCL_SMAC_WITH_NET, PCL_SMAC_WITH_SIM).
add_library(pcl_smac_tool_common STATIC common/progress_bar.cpp common/tool_main.cpp
            common/scan_limit_options.cpp common/parse_options.cpp common/group_options.cpp
            common/project_scans.cpp)
target_include_directories(pcl_smac_tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcl_smac_tool_common PUBLIC pcl_smac_core Boost::program_options)
pcl_smac_set_warnings(pcl_smac_tool_common)

function(pcl_smac_tool name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE pcl_smac_tool_common ${ARG_LIBS})
  pcl_smac_set_warnings(${name})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# Core: projection figures, panoptic evaluation with the SemanticKITTI reference's figures.
pcl_smac_tool(smac_project SOURCES smac_project.cpp)
pcl_smac_tool(smac_evaluate SOURCES smac_evaluate.cpp)

# The facade, as a user of pcl::SMACPanopticSegmentation runs it: one scan (smac_segment)
# and a dataset of scans (smac_infer).
pcl_smac_tool(smac_segment SOURCES smac_segment.cpp LIBS pcl_smac_facade)
pcl_smac_tool(smac_infer SOURCES smac_infer.cpp LIBS pcl_smac_facade)

# The simulator: the dataset writer, the realism report, the sensor fit from real scans.
if(PCL_SMAC_WITH_SIM)
  pcl_smac_tool(smac_simulate SOURCES smac_simulate.cpp LIBS pcl_smac_sim)
  pcl_smac_tool(smac_sim_report SOURCES smac_sim_report.cpp LIBS pcl_smac_sim)
  pcl_smac_tool(smac_fit_sensor SOURCES smac_fit_sensor.cpp LIBS pcl_smac_sim)
endif()

# The network: scoring a model (on simulated scans too when the simulator is built),
# a model file's description (and its sensor restamped), weight averages, AdaBN adaptation, pseudo-labels for
# self-training, training charts; training itself and the input-swap study need both.
if(PCL_SMAC_WITH_NET)
  pcl_smac_tool(smac_score_model SOURCES smac_score_model.cpp LIBS pcl_smac_net)
  if(PCL_SMAC_WITH_SIM)
    target_link_libraries(smac_score_model PRIVATE pcl_smac_sim)
    target_compile_definitions(smac_score_model PRIVATE PCL_SMAC_HAVE_SIM=1)
  endif()
  pcl_smac_tool(smac_model_info SOURCES smac_model_info.cpp LIBS pcl_smac_net)
  pcl_smac_tool(smac_average_models SOURCES smac_average_models.cpp LIBS pcl_smac_net)
  pcl_smac_tool(smac_adapt_bn SOURCES smac_adapt_bn.cpp LIBS pcl_smac_train)
  pcl_smac_tool(smac_adapt_prior SOURCES smac_adapt_prior.cpp LIBS pcl_smac_train)
  pcl_smac_tool(smac_pseudo_label SOURCES smac_pseudo_label.cpp LIBS pcl_smac_net)
  pcl_smac_tool(smac_plot_training SOURCES smac_plot_training.cpp LIBS pcl_smac_train)
endif()
if(PCL_SMAC_WITH_NET AND PCL_SMAC_WITH_SIM)
  pcl_smac_tool(smac_train SOURCES smac_train.cpp train/training_sources.cpp LIBS pcl_smac_train pcl_smac_sim)
  pcl_smac_tool(smac_swap_channels SOURCES smac_swap_channels.cpp LIBS pcl_smac_net pcl_smac_sim)
endif()

if(PCL_SMAC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
