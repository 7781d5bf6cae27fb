# The layers, one library each: core (no LibTorch), sim (Embree), net (LibTorch), and
# the PCL facade that ties them together.

function(pcl_smac_library name export_name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(pcl_smac::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  pcl_smac_set_warnings(${name})
  install(TARGETS ${name} EXPORT pcl_smacTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

file(GLOB PCL_SMAC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
pcl_smac_library(pcl_smac_core core
  SOURCES ${PCL_SMAC_CORE_SOURCES}
  PUBLIC_LIBS pcl_common pcl_io pcl_kdtree pcl_search pcl_filters pcl_segmentation Eigen3::Eigen
              Threads::Threads
  PRIVATE_LIBS yaml-cpp TBB::tbb PkgConfig::PLPLOT)
target_compile_definitions(pcl_smac_core PRIVATE
  PCL_SMAC_SOURCE_DATA_DIR="${PCL_SMAC_SOURCE_DATA_DIR}"
  PCL_SMAC_INSTALL_DATA_DIR="${PCL_SMAC_INSTALL_DATA_DIR}")

file(GLOB PCL_SMAC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
if(PCL_SMAC_SIM_SOURCES)
  pcl_smac_library(pcl_smac_sim sim
    SOURCES ${PCL_SMAC_SIM_SOURCES}
    PUBLIC_LIBS pcl_smac_core
    PRIVATE_LIBS embree TBB::tbb)
endif()

file(GLOB PCL_SMAC_NET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/net/*.cpp)
if(PCL_SMAC_NET_SOURCES)
  pcl_smac_library(pcl_smac_net net
    SOURCES ${PCL_SMAC_NET_SOURCES}
    PUBLIC_LIBS pcl_smac_core ${TORCH_LIBRARIES}
    PRIVATE_LIBS yaml-cpp)
  if(TARGET pcl_smac_sim)
    target_link_libraries(pcl_smac_net PUBLIC pcl_smac_sim)
  endif()
  # LibTorch's headers dominate the compile time of every file of the library: parse them
  # once per build (the tests do the same).
  target_precompile_headers(pcl_smac_net PRIVATE <torch/torch.h>)
  # The fused CLSA kernel's exp loop vectorises only when the compiler may assume that
  # float compares and conversions do not trap (they do not: no FP exceptions are enabled).
  # Its options differ from the library's, so it parses the headers itself.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/net/clsa_kernels.cpp PROPERTIES
      COMPILE_OPTIONS -fno-trapping-math SKIP_PRECOMPILE_HEADERS ON)
  endif()
endif()

file(GLOB PCL_SMAC_FACADE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pcl/*.cpp)
if(PCL_SMAC_FACADE_SOURCES)
  pcl_smac_library(pcl_smac_facade pcl_smac
    SOURCES ${PCL_SMAC_FACADE_SOURCES}
    PUBLIC_LIBS pcl_smac_core)
  # The network is linked privately (no LibTorch in the facade's headers); a build
  # without it still has the facade, usable with setSemanticBackend().
  if(TARGET pcl_smac_net)
    target_link_libraries(pcl_smac_facade PRIVATE pcl_smac_net)
    target_compile_definitions(pcl_smac_facade PRIVATE PCL_SMAC_HAVE_NET=1)
  endif()
endif()
