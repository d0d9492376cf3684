# naowalk_geometry: header-only planar poses (pose2d.h, C++ standard library only), shared by
# the walk engine and the controller seam without the seam needing the engine.
add_library(naowalk_geometry INTERFACE)
target_include_directories(naowalk_geometry INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:include>)
naowalk_add_test(walk_pose2d_test SOURCES pose2d_test.cc LIBS naowalk_geometry)

# naowalk_walk: the pure walk engine (C++ standard library + Eigen only).
add_library(naowalk_walk
  leg_kinematics.cc
  lipm.cc
  lqg.cc
  walk_params.cc
  planners.cc
  footstep_planner.cc
  state_machine.cc
  engine.cc
  lqg_experiment.cc
)
target_include_directories(naowalk_walk PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(naowalk_walk PUBLIC Eigen3::Eigen naowalk_geometry PRIVATE naowalk_warnings)

naowalk_add_test(walk_leg_kinematics_test SOURCES leg_kinematics_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_lipm_test SOURCES lipm_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_lqg_test SOURCES lqg_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_engine_test SOURCES engine_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_planners_test SOURCES planners_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_footstep_planner_test SOURCES footstep_planner_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_state_machine_test SOURCES state_machine_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_params_test SOURCES walk_params_test.cc LIBS naowalk_walk)
naowalk_add_test(walk_lqg_experiment_test SOURCES lqg_experiment_test.cc LIBS naowalk_walk)

if(NAOWALK_BUILD_BENCHMARKS)
  add_executable(walk_benchmark walk_benchmark.cc)
  target_link_libraries(walk_benchmark PRIVATE naowalk_walk benchmark::benchmark naowalk_warnings)
endif()
