# naowalk_agent: a loop::Controller playing one robot on an rcssserver3d over TCP.
add_library(naowalk_agent
  agent_run.cc
  messages.cc
  perception.cc
  server_link.cc
  session_start.cc
)
target_include_directories(naowalk_agent PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(naowalk_agent PUBLIC naowalk_protocol naowalk_loop naowalk_sim PRIVATE naowalk_warnings)
