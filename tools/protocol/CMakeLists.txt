# naowalk_protocol: rcssserver3d's agent and monitor protocol, both ends, std only: the
# S-expression reader and writer, the names per robot type, the perception text, what comes to a
# server (agent and trainer messages) and the frame codec. No dependency on loop or sim.
add_library(naowalk_protocol
  frame.cc
  messages_in.cc
  names.cc
  perception_text.cc
  sexp.cc
)
target_include_directories(naowalk_protocol PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(naowalk_protocol PRIVATE naowalk_warnings)
naowalk_add_test(protocol_test SOURCES protocol_test.cc LIBS naowalk_protocol)
