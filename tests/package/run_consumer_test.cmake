# The installed package from another project, in the two configurations a user meets:
#  1. the full package (this build tree, installed): find_package(pcl_smac) and pkg-config
#     consumers build and run; every installed shared library carries a SONAME, and the
#     facade's link closure holds no training code (libpcl_smac_train is for the tools);
#  2. a core-only package (this source tree configured with PCL_SMAC_WITH_NET=OFF and
#     PCL_SMAC_WITH_SIM=OFF, built and installed): find_package(pcl_smac COMPONENTS core)
#     finds no LibTorch, the facade runs with the consumer's own SemanticBackend, and asking
#     for the network component fails.
# Fails on any step's error.
cmake_minimum_required(VERSION 3.16)  # policies of script mode (IN_LIST, list(POP_FRONT))
file(REMOVE_RECURSE ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# Builds the consumer project against PREFIX (COMPONENTS: "" or a list) and runs both programs.
function(build_consumers prefix build components)
  run("consumer configure (${build})" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/consumer -B ${build}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release "-DPCL_SMAC_COMPONENTS=${components}")
  run("consumer build (${build})" ${CMAKE_COMMAND} --build ${build})
  set(ENV{PCL_SMAC_DATA_DIR} ${prefix}/share/pcl_smac)
  run("consumer run (${build})" ${build}/consumer)
  if(NOT run_output MATCHES "classes=20 things=8")
    message(FATAL_ERROR "consumer printed an unexpected result: ${run_output}")
  endif()
  run("facade consumer run (${build})" ${build}/consumer_facade)
  if(NOT run_output MATCHES "points=200 cars=200 instances=1")
    message(FATAL_ERROR "facade consumer printed an unexpected result: ${run_output}")
  endif()
  message(STATUS "${build}: ${run_output}")
endfunction()

# The pcl_smac libraries a shared library needs, directly and through each other.
function(pcl_smac_closure lib_dir lib out_var)
  set(todo ${lib})
  set(seen)
  while(todo)
    list(POP_FRONT todo current)
    list(APPEND seen ${current})
    run("readelf -d ${current}" readelf -d ${lib_dir}/${current})
    string(REGEX MATCHALL "\\(NEEDED\\)[^[]*\\[libpcl_smac[^]]*\\]" needed "${run_output}")
    foreach(n ${needed})
      string(REGEX REPLACE ".*\\[(.*)\\]" "\\1" n "${n}")
      if(NOT n IN_LIST seen AND NOT n IN_LIST todo)
        list(APPEND todo ${n})
      endif()
    endforeach()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

# 1. The full package.
set(prefix ${WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix})
file(GLOB lib_dirs LIST_DIRECTORIES true ${prefix}/lib ${prefix}/lib64 ${prefix}/lib/*-linux-gnu)
foreach(dir ${lib_dirs})
  if(EXISTS ${dir}/libpcl_smac_core.so)
    set(lib_dir ${dir})
  endif()
endforeach()
if(NOT lib_dir)
  message(FATAL_ERROR "no installed libpcl_smac_core.so under ${prefix}")
endif()
file(GLOB libs RELATIVE ${lib_dir} ${lib_dir}/libpcl_smac*.so)
foreach(lib ${libs})
  run("readelf -d ${lib}" readelf -d ${lib_dir}/${lib})
  if(NOT run_output MATCHES "\\(SONAME\\)[^\n]*\\[${lib}\\.[0-9]+\\.[0-9]+\\]")
    message(FATAL_ERROR "${lib} has no versioned SONAME:\n${run_output}")
  endif()
endforeach()
pcl_smac_closure(${lib_dir} libpcl_smac_facade.so closure)
message(STATUS "the facade's link closure: ${closure}")
if(NOT closure MATCHES "libpcl_smac_net")
  message(FATAL_ERROR "the full facade does not link the network library: ${closure}")
endif()
if(closure MATCHES "libpcl_smac_train")
  message(FATAL_ERROR "the facade's link closure holds the training library: ${closure}")
endif()
if(NOT EXISTS ${lib_dir}/libpcl_smac_train.so)
  message(FATAL_ERROR "the full package has no training library")
endif()
build_consumers(${prefix} ${WORK_DIR}/build "")
# pkg-config, as PCL's own files are used: the core consumer from its flags alone.
set(ENV{PKG_CONFIG_PATH} ${lib_dir}/pkgconfig)
run("pkg-config pcl_smac_core" pkg-config --cflags --libs pcl_smac_core)
string(STRIP "${run_output}" pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
run("c++ with pkg-config's flags" c++ -std=c++17 ${SOURCE_DIR}/tests/package/consumer/main.cpp ${pc_flags}
    -Wl,-rpath,${lib_dir} -o ${WORK_DIR}/consumer_pkg_config)
set(ENV{PCL_SMAC_DATA_DIR} ${prefix}/share/pcl_smac)
run("pkg-config consumer run" ${WORK_DIR}/consumer_pkg_config)
if(NOT run_output MATCHES "classes=20 things=8")
  message(FATAL_ERROR "pkg-config consumer printed an unexpected result: ${run_output}")
endif()
run("pkg-config pcl_smac" pkg-config --exists pcl_smac)

# 2. The core-only package: no LibTorch, no Embree. Built without optimisation: this checks
# the build and the package, not speed.
set(core_prefix ${WORK_DIR}/core_prefix)
run("core-only configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/core_build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O0 -DPCL_SMAC_WITH_NET=OFF -DPCL_SMAC_WITH_SIM=OFF
    -DPCL_SMAC_BUILD_TESTS=OFF -DPCL_SMAC_BUILD_TOOLS=OFF)
include(ProcessorCount)
ProcessorCount(jobs)
run("core-only build" ${CMAKE_COMMAND} --build ${WORK_DIR}/core_build -j ${jobs})
run("core-only install" ${CMAKE_COMMAND} --install ${WORK_DIR}/core_build --prefix ${core_prefix})
file(GLOB_RECURSE core_libs ${core_prefix}/*.so)
foreach(lib ${core_libs})
  if(lib MATCHES "pcl_smac_(net|train|sim)")
    message(FATAL_ERROR "the core-only package installed ${lib}")
  endif()
endforeach()
build_consumers(${core_prefix} ${WORK_DIR}/core_consumer "core")
file(STRINGS ${WORK_DIR}/core_consumer/CMakeCache.txt torch_entries REGEX "^Torch_DIR")
if(torch_entries)
  message(FATAL_ERROR "find_package(pcl_smac COMPONENTS core) looked for LibTorch: ${torch_entries}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/consumer -B ${WORK_DIR}/core_consumer_net
                        -DCMAKE_PREFIX_PATH=${core_prefix} -DPCL_SMAC_COMPONENTS=net
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "find_package(pcl_smac COMPONENTS net) succeeded on a package without the network")
endif()
