# naowalk_loop: the one layer that couples walk/ and sim/; scenarios and scoring.
add_library(naowalk_loop
  closed_loop.cc
  controller_registry.cc
  episode.cc
  servo_stage.cc
  golden_run.cc
  mlp_policy.cc
  noise_file.cc
  paper_controller.cc
  policy_record.cc
  push_recovery.cc
  residual_observation.cc
  residual_policy_controller.cc
  run_log.cc
  run_report.cc
  run_task.cc
  scenario.cc
  simspark_recording.cc
  walk_params_file.cc
)
target_include_directories(naowalk_loop PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(naowalk_loop PUBLIC naowalk_geometry naowalk_sim naowalk_walk naowalk_common
                                   PRIVATE naowalk_config Threads::Threads naowalk_warnings)

if(NAOWALK_BUILD_BENCHMARKS)
  add_executable(loop_benchmark loop_benchmark.cc)
  target_link_libraries(loop_benchmark PRIVATE naowalk_loop benchmark::benchmark naowalk_warnings)
  target_compile_definitions(loop_benchmark PRIVATE NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(loop_memory memory_report.cc)
  target_link_libraries(loop_memory PRIVATE naowalk_loop naowalk_warnings)
  target_compile_definitions(loop_memory PRIVATE NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

naowalk_add_test(loop_golden_run_test SOURCES golden_run_test.cc LIBS naowalk_loop)
naowalk_add_test(loop_robot_description_test SOURCES robot_description_test.cc LIBS naowalk_loop)
naowalk_add_test(loop_fork_test SOURCES fork_test.cc LIBS naowalk_loop)
naowalk_add_test(loop_episode_test SOURCES episode_test.cc LIBS naowalk_loop)
# The push-recovery table on a coarse bisection: the old tool's brackets, for any thread count.
naowalk_add_test(loop_push_recovery_test SOURCES push_recovery_test.cc LIBS naowalk_loop)
# The run log written, read back and drawn the same both ways (with the renderer: the HUD text too).
naowalk_add_test(loop_run_log_test SOURCES run_log_test.cc LIBS naowalk_loop naowalk_common)
if(TARGET loop_run_log_test AND TARGET naowalk_render)
  target_link_libraries(loop_run_log_test PRIVATE naowalk_render)
  target_compile_definitions(loop_run_log_test PRIVATE NAOWALK_HAVE_RENDER)
endif()
naowalk_add_test(loop_mlp_policy_test SOURCES mlp_policy_test.cc LIBS naowalk_loop naowalk_config)
# The run task: its player and action path walk alike, its tick allocates nothing.
naowalk_add_test(loop_run_task_test SOURCES run_task_test.cc LIBS naowalk_loop naowalk_config)
# The policy file and its digest, as every record of a run names them.
naowalk_add_test(loop_policy_record_test SOURCES policy_record_test.cc LIBS naowalk_loop naowalk_common)
