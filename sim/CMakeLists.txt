# naowalk_sim: URDF -> ODE world (written next). The renderer is its own target.
if(NAOWALK_WITH_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
