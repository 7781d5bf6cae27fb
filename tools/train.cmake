# smac_train: trains SmacNet on simulated scans (in memory) or a SemanticKITTI directory.
if(TARGET pcl_smac_net)
  set(_smac_train_libs pcl_smac_net)
  if(TARGET pcl_smac_sim)
    list(APPEND _smac_train_libs pcl_smac_sim)
  endif()
  pcl_smac_tool(smac_train SOURCES smac_train.cpp train/training_sources.cpp LIBS ${_smac_train_libs})
  if(TARGET pcl_smac_sim)
    target_compile_definitions(smac_train PRIVATE PCL_SMAC_HAVE_SIM=1)
  endif()
endif()

# smac_score_model: scores a model on held-out simulated scans and SemanticKITTI frames.
if(TARGET pcl_smac_net)
  pcl_smac_tool(smac_score_model SOURCES smac_score_model.cpp LIBS ${_smac_train_libs})
  if(TARGET pcl_smac_sim)
    target_compile_definitions(smac_score_model PRIVATE PCL_SMAC_HAVE_SIM=1)
  endif()
endif()

# smac_adapt_bn: BatchNorm statistics of a model re-estimated on unlabelled target scans.
if(TARGET pcl_smac_net)
  pcl_smac_tool(smac_adapt_bn SOURCES smac_adapt_bn.cpp LIBS pcl_smac_net)
endif()

# smac_plot_training: the chart of a training log (PNG and SVG).
if(TARGET pcl_smac_net)
  pcl_smac_tool(smac_plot_training SOURCES smac_plot_training.cpp LIBS pcl_smac_net)
endif()
