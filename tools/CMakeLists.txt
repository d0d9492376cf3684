# Thin executables and their shared helpers.
add_library(naowalk_common
  common/atomic_file.cc
  common/cli_args.cc
  common/summary.cc
)
target_include_directories(naowalk_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(naowalk_common PRIVATE naowalk_warnings)

add_executable(naowalk
  naowalk.cc
  cmd_model_stand.cc
  cmd_walk.cc
  walk_outputs.cc
  cmd_stubs_tmp.cc
)
target_compile_definitions(naowalk PRIVATE NAOWALK_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(naowalk PRIVATE naowalk_loop naowalk_sim naowalk_common naowalk_warnings)
if(TARGET naowalk_render)
  target_link_libraries(naowalk PRIVATE naowalk_render)
  target_compile_definitions(naowalk PRIVATE NAOWALK_HAVE_RENDER)
endif()
