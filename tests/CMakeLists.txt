# One gtest executable per layer folder (tests/core, tests/sim, tests/net, tests/pcl,
# tests/tools); each file in a folder is one component's tests.
find_package(GTest REQUIRED)
include(GoogleTest)

set(PCL_SMAC_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real scans for tests (../shared/data); tests skip when absent")

function(pcl_smac_test_folder folder)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(name pcl_smac_${folder}_tests)
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PCL_SMAC_SHARED_DATA="${PCL_SMAC_SHARED_DATA_DIR}"
    PCL_SMAC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PCL_SMAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PCL_SMAC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  pcl_smac_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${folder})
endfunction()

pcl_smac_test_folder(core LIBS pcl_smac_core)
pcl_smac_test_folder(sim LIBS pcl_smac_sim)
pcl_smac_test_folder(net LIBS pcl_smac_train pcl_smac_sim)
# LibTorch's headers dominate the compile time of every net test file: parse them once,
# and do not optimise the test code itself (the work is in LibTorch and the libraries).
target_precompile_headers(pcl_smac_net_tests PRIVATE <torch/torch.h> <gtest/gtest.h>)
target_compile_options(pcl_smac_net_tests PRIVATE -O0)
# Tests of the network library's internals include its private headers.
target_include_directories(pcl_smac_net_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/net)
# The data-parallel training test runs smac_train processes.
target_compile_definitions(pcl_smac_net_tests PRIVATE PCL_SMAC_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
pcl_smac_test_folder(pcl LIBS pcl_smac_facade)
# tests/pcl runs the example programs.
add_dependencies(pcl_smac_pcl_tests smac_segment smac_infer)
pcl_smac_test_folder(tools LIBS pcl_smac_core)
# Tool tests run the built programs; they find them through this directory.
target_compile_definitions(pcl_smac_tools_tests PRIVATE PCL_SMAC_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")

# The installed package works from another project (configure, build, run a consumer).
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/package_test
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer_test.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 900)
