# libFuzzer targets for every parser (see docs/hardening.md). Built only with
# -DPCL_SMAC_BUILD_FUZZERS=ON and clang; scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PCL_SMAC_BUILD_FUZZERS needs clang (libFuzzer): "
                      "configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

set(PCL_SMAC_FUZZERS)
function(pcl_smac_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  pcl_smac_set_warnings(${name})
  set(PCL_SMAC_FUZZERS ${PCL_SMAC_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

pcl_smac_fuzzer(fuzz_read_bin LIBS pcl_smac_core)
pcl_smac_fuzzer(fuzz_read_labels LIBS pcl_smac_core)
pcl_smac_fuzzer(fuzz_class_config LIBS pcl_smac_core)
pcl_smac_fuzzer(fuzz_sensor_yaml LIBS pcl_smac_core)
pcl_smac_fuzzer(fuzz_read_pcd LIBS pcl_smac_core)
pcl_smac_fuzzer(fuzz_range_projection LIBS pcl_smac_core)
pcl_smac_fuzzer(fuzz_panoptic_params LIBS pcl_smac_core)

# Scene files are the simulator library's.
if(PCL_SMAC_WITH_SIM)
  pcl_smac_fuzzer(fuzz_scene_yaml LIBS pcl_smac_sim)
endif()

# The model file loader is the network library's.
if(PCL_SMAC_WITH_NET)
  pcl_smac_fuzzer(fuzz_model_file LIBS pcl_smac_net)
endif()

add_custom_target(pcl_smac_fuzzers DEPENDS ${PCL_SMAC_FUZZERS})
