# bench_training: one smac_train step phase by phase (batch, forward, each loss, backward,
# SGD) and the operators with the largest self CPU time under LibTorch's profiler.
if(TARGET pcl_smac_net)
  pcl_smac_benchmark(bench_training SOURCES bench_training.cpp LIBS pcl_smac_net)
endif()
