# The layers, one library each (docs/architecture.md):
#   pcl_smac_core    one folder per stage (no LibTorch): range/ (sensor, projection, KNN),
#                    bev/ (grid, SMA, BFS), cluster/ (instance back-ends), pipeline/,
#                    eval/ (evaluator, reports, figures), io/ (formats, limits, files)
#   pcl_smac_sim     the scene simulator (Embree)                      PCL_SMAC_WITH_SIM
#   pcl_smac_net     network inference: model, blocks, CLSA kernels,   PCL_SMAC_WITH_NET
#                    model files, the semantic backend (LibTorch)
#   pcl_smac_train   training: data, losses, optimisation step,        PCL_SMAC_WITH_NET
#                    trainer, data-parallel groups, training plots
#   pcl_smac_facade  pcl::SMACPanopticSegmentation; links pcl_smac_net privately when it is
#                    built (no training code in its link closure), else takes the user's
#                    SemanticBackend only.
# Shared libraries carry the project's version and a SONAME of its major.minor (the ABI may
# change between minor versions before 1.0).

function(pcl_smac_library name export_name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  add_library(${name} ${ARG_SOURCES})
  add_library(pcl_smac::${export_name} ALIAS ${name})
  # No <target>_EXPORTS define: every symbol is exported (no visibility macros), and the
  # libraries' files then compile with the same flags whether shared or static.
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} DEFINE_SYMBOL ""
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  pcl_smac_set_warnings(${name})
  install(TARGETS ${name} EXPORT pcl_smacTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

pcl_smac_library(pcl_smac_core core
  SOURCES
    core/class_config.cpp core/stage_observer.cpp core/memory_reuse.cpp
    core/range/sensor.cpp core/range/sensor_calibration.cpp core/range/range_projection.cpp
    core/range/knn.cpp core/range/laser_runs.cpp core/range/laser_fit.cpp
    core/bev/bev_grid.cpp core/bev/sma.cpp core/bev/sma_windows.cpp core/bev/radius_bfs.cpp
    core/cluster/instance_backends.cpp core/cluster/hdbscan.cpp core/cluster/mean_shift.cpp
    core/pipeline/panoptic_pipeline.cpp core/pipeline/panoptic_params.cpp core/pipeline/semantic_backend.cpp
    core/pipeline/oracle_backend.cpp core/pipeline/voting.cpp core/pipeline/threads.cpp
    core/pipeline/memory_budget.cpp core/pipeline/class_prior_shift.cpp
    core/eval/panoptic_evaluator.cpp core/eval/panoptic_report.cpp core/eval/panoptic_render.cpp
    core/eval/panoptic_figure.cpp core/eval/range_figure.cpp core/eval/image_output.cpp core/eval/plot.cpp
    core/io/formats.cpp core/io/pcd_header_check.cpp core/io/atomic_file.cpp core/io/read_file.cpp
    core/io/limits.cpp core/io/dataset.cpp core/io/data_paths.cpp core/io/yaml_fields.cpp
  PUBLIC_LIBS pcl_common pcl_io pcl_kdtree pcl_search pcl_filters pcl_segmentation Eigen3::Eigen
              Threads::Threads
  PRIVATE_LIBS yaml-cpp PkgConfig::PLPLOT $<TARGET_NAME_IF_EXISTS:OpenMP::OpenMP_CXX>)
# The core's private headers are included as "core/<stage>/<name>.h" from src/.
target_include_directories(pcl_smac_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pcl_smac_core PRIVATE
  PCL_SMAC_SOURCE_DATA_DIR="${PCL_SMAC_SOURCE_DATA_DIR}"
  PCL_SMAC_INSTALL_DATA_DIR="${PCL_SMAC_INSTALL_DATA_DIR}")

if(PCL_SMAC_WITH_SIM)
  pcl_smac_library(pcl_smac_sim sim
    SOURCES
      sim/backdrop.cpp sim/domain_randomization.cpp sim/lidar_model.cpp sim/mesh.cpp
      sim/ray_caster.cpp sim/remission_texture.cpp sim/road.cpp sim/scan_statistics.cpp sim/shape_statistics.cpp
      sim/simulator.cpp sim/thing_models.cpp
      # the scene generator: the shared layout, then one file per part of a scene
      sim/scene_generator.cpp sim/scene_layout.cpp sim/occupancy_map.cpp sim/terrain_profile.cpp
      sim/streets.cpp sim/frontage.cpp sim/vegetation.cpp sim/street_furniture.cpp
      sim/vehicles.cpp sim/pedestrians.cpp
      sim/scene_file.cpp
    PUBLIC_LIBS pcl_smac_core
    PRIVATE_LIBS embree TBB::tbb yaml-cpp)
  # Scene files are read through the core's YAML access (core/io/yaml_fields.h).
  target_include_directories(pcl_smac_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

if(PCL_SMAC_WITH_NET)
  pcl_smac_library(pcl_smac_net net
    SOURCES
      net/net_backend.cpp net/batch_norm_hook.cpp net/blocks.cpp net/clsa_kernels.cpp
      net/image_tensors.cpp net/model_io.cpp net/net_config.cpp net/sensor_header_fields.cpp net/sma_torch.cpp net/smac_net.cpp
      net/weight_average.cpp
    PUBLIC_LIBS pcl_smac_core ${TORCH_LIBRARIES})
  # LibTorch's headers dominate the compile time of every file of the network libraries:
  # parse them once per build (the tests do the same).
  target_precompile_headers(pcl_smac_net PRIVATE <torch/torch.h>)
  # The fused CLSA kernel's exp loop vectorises only when the compiler may assume that
  # float compares and conversions do not trap (they do not: no FP exceptions are enabled).
  # Its options differ from the library's, so it parses the headers itself.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/net/clsa_kernels.cpp PROPERTIES
      COMPILE_OPTIONS -fno-trapping-math SKIP_PRECOMPILE_HEADERS ON)
  endif()

  pcl_smac_library(pcl_smac_train train
    SOURCES
      net/batchnorm_adaptation.cpp net/class_prior_adaptation.cpp net/distributed.cpp net/listen_address.cpp net/losses.cpp
      net/trainer.cpp net/trainer_distributed.cpp net/training_data.cpp net/training_plot.cpp
      net/training_step.cpp
    PUBLIC_LIBS pcl_smac_net)
  target_precompile_headers(pcl_smac_train REUSE_FROM pcl_smac_net)
endif()

pcl_smac_library(pcl_smac_facade pcl_smac
  SOURCES pcl/smac_panoptic_segmentation.cpp pcl/facade_support.cpp
  PUBLIC_LIBS pcl_smac_core)
# The network is linked privately (no LibTorch in the facade's headers); a build without it
# still has the facade, usable with setSemanticBackend().
if(PCL_SMAC_WITH_NET)
  target_link_libraries(pcl_smac_facade PRIVATE pcl_smac_net)
  target_compile_definitions(pcl_smac_facade PRIVATE PCL_SMAC_HAVE_NET=1)
endif()
