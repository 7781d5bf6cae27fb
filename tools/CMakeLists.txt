# Command-line tools. Each tool is one .cpp; tools/common holds what they share
# (entry point with error handling, option parsing with --help, progress bar).
add_library(pcl_smac_tool_common STATIC common/progress_bar.cpp common/tool_main.cpp
            common/scan_limit_options.cpp common/parse_options.cpp common/group_options.cpp)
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

pcl_smac_tool(smac_project SOURCES smac_project.cpp)

# Further tools register themselves in tools/*.cmake (one file per tool family).
file(GLOB PCL_SMAC_TOOL_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${PCL_SMAC_TOOL_FRAGMENTS})
  include(${fragment})
endforeach()
if(PCL_SMAC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
