# naowalk_server: naowalk's world behind rcssserver3d's agent and monitor ports (naowalk serve).
add_library(naowalk_server
  field_vision.cc
  server.cc
  vision_noise.cc
  world_perception.cc
)
target_include_directories(naowalk_server PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(naowalk_server PUBLIC naowalk_protocol naowalk_sim PRIVATE naowalk_warnings)
