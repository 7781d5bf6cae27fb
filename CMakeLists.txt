cmake_minimum_required(VERSION 3.16)
# C is enabled because PCL's find_package goes through VTK's config, which needs it.
project(pcl_smac VERSION 0.1.0 LANGUAGES C CXX)

# Release by default for this project only; consumers and -DCMAKE_BUILD_TYPE win.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(BUILD_SHARED_LIBS "Build the libraries shared (with a SONAME), as PCL ships its own" ON)
option(PCL_SMAC_WITH_NET "Build the LibTorch network libraries (inference and training); OFF: a core-only build, semantics from the user's SemanticBackend" ON)
option(PCL_SMAC_WITH_SIM "Build the Embree scene simulator" ON)
option(PCL_SMAC_BUILD_TESTS "Build the test suite (it needs the network and the simulator)" ${PROJECT_IS_TOP_LEVEL})
option(PCL_SMAC_BUILD_TOOLS "Build the command-line tools and examples" ON)
option(PCL_SMAC_BUILD_BENCHMARKS "Build the benchmark tools" ON)
option(PCL_SMAC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PCL_SMAC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; implies PCL_SMAC_SANITIZE)" OFF)
option(PCL_SMAC_FUZZ_WITH_SANITIZERS
       "Fuzzers with ASan + UBSan; OFF builds them plain, to run under valgrind, which also sees the writes of uninstrumented libraries such as PCL"
       ON)

include(GNUInstallDirs)
include(PclSmacWarnings)

find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree search filters segmentation)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(TBB REQUIRED)
# OpenMP: the core's parallel loops (the KNN vote) run on the runtime LibTorch uses. Optional:
# clang builds without libomp (the fuzz and TSan builds) run those loops on one thread.
find_package(OpenMP COMPONENTS CXX)
find_package(Threads REQUIRED)
if(PCL_SMAC_WITH_SIM)
  find_package(embree 3 REQUIRED)
endif()
if(PCL_SMAC_WITH_NET)
  find_package(Torch REQUIRED)
endif()
if(PCL_SMAC_BUILD_TESTS AND NOT (PCL_SMAC_WITH_NET AND PCL_SMAC_WITH_SIM AND PCL_SMAC_BUILD_TOOLS))
  message(FATAL_ERROR "PCL_SMAC_BUILD_TESTS needs PCL_SMAC_WITH_NET, PCL_SMAC_WITH_SIM and PCL_SMAC_BUILD_TOOLS "
                      "(the suite trains and runs the network on simulated scans, and runs the tools)")
endif()
# Installed tools and examples find the installed libraries wherever the prefix is.
file(RELATIVE_PATH _pcl_smac_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_pcl_smac_bin_to_lib}")
# PLplot draws the charts and the renders' text (cairo memory device, SVG device).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

if(PCL_SMAC_BUILD_FUZZERS)
  if(PCL_SMAC_FUZZ_WITH_SANITIZERS)
    set(PCL_SMAC_SANITIZE ON)
  else()
    # valgrind (Debian 12's 3.19) cannot read clang's default DWARF 5.
    add_compile_options(-gdwarf-4)
  endif()
  # Coverage instrumentation for the library code the fuzz targets reach.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(PCL_SMAC_SANITIZE)
  # ASan + UBSan on the project's own code; any UB report aborts (no recovery), so
  # tests and fuzzers fail on it. See docs/hardening.md and scripts/sanitize.sh.
  # float-cast-overflow is not part of gcc's "undefined" group; NaN / Inf -> int casts are
  # exactly the bugs bad scans trigger, so it is named explicitly.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  # Line tables are all a sanitizer report needs (file:line in every frame); full debug
  # information of LibTorch's templates would make the sanitizer builds much slower.
  # -O1, as the sanitizers' own documentation advises: their reports and checks are the same,
  # and the instrumented build of LibTorch's templates compiles in about two thirds of the
  # time of -O2 (docs/hardening.md, "CI"). Target options (-O0 of the network tests) still win.
  add_compile_options(-g1 -O1)
endif()

set(PCL_SMAC_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(PCL_SMAC_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/pcl_smac")

add_subdirectory(src)
if(PCL_SMAC_BUILD_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(examples)
endif()
if(PCL_SMAC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PCL_SMAC_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(PclSmacPackage)
