# Installs the libraries, headers and data, and an exported CMake package so that
# find_package(pcl_smac) works from another project after `cmake --install`.
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/pcl_smac DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/data/semantic-kitti.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_smac)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/sensors ${PROJECT_SOURCE_DIR}/data/models
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_smac OPTIONAL)
if(EXISTS ${PROJECT_SOURCE_DIR}/data/samples)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/samples DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_smac)
endif()

install(EXPORT pcl_smacTargets NAMESPACE pcl_smac:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_smac)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pcl_smacConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pcl_smacConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_smac)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pcl_smacConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pcl_smacConfig.cmake ${PROJECT_BINARY_DIR}/pcl_smacConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_smac)

# pkg-config files, as PCL ships them (pcl_common.pc, ...): pcl_smac_core and pcl_smac (the
# facade). The network libraries are for CMake consumers: LibTorch has no pkg-config file.
# A shared facade needs nothing more at the consumer's link; a static one its network too.
if(PCL_SMAC_WITH_NET AND NOT BUILD_SHARED_LIBS)
  set(PCL_SMAC_FACADE_PRIVATE_LIBS "-lpcl_smac_net")
else()
  set(PCL_SMAC_FACADE_PRIVATE_LIBS "")
endif()
# Relocatable: the prefix is found from the file's own place (cmake --install --prefix DIR).
file(RELATIVE_PATH PCL_SMAC_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" PCL_SMAC_PC_TO_PREFIX "${PCL_SMAC_PC_TO_PREFIX}")
foreach(pc pcl_smac_core pcl_smac)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
