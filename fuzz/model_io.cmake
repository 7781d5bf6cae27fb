# The model file parser lives in pcl_smac_net (LibTorch); its fuzz target exists only when
# that library does. LibTorch itself is not instrumented: the target checks our header
# handling and what LibTorch's archive reader is handed.
if(TARGET pcl_smac_net)
  pcl_smac_fuzzer(fuzz_model_file LIBS pcl_smac_net)
endif()
