# naowalk_sim: a URDF robot in a native ODE world with SimSpark's physics, servos and sensors.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)

# naowalk_config: the strict YAML reader and writer every configuration file goes through; the
# only target that links yaml-cpp, and PRIVATE: strict_yaml.h shows none of it, so no other
# target gets yaml-cpp's headers (the layers_check test holds every other file to that). No ODE,
# no urdfdom.
add_library(naowalk_config strict_yaml.cc)
target_include_directories(naowalk_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(naowalk_config PRIVATE yaml-cpp naowalk_warnings)

# The sensor model alone: plain values in, SensorReadings out; no ODE (sensor_model.h).
add_library(naowalk_sensor_model sensor_model.cc)
target_include_directories(naowalk_sensor_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(naowalk_sensor_model PUBLIC Eigen3::Eigen PRIVATE naowalk_warnings)

# The world (sim/world.h) is split by stage, MuJoCo-like: world_build.cc, world_step.cc,
# world_state.cc, world_hash.cc and ode_errors.cc share the private sim/world_internal.h.
add_library(naowalk_sim
  beam.cc
  ode_errors.cc
  robot_model.cc
  scene_from_pose.cc
  self_collision_rule.cc
  world_build.cc
  world_config.cc
  world_hash.cc
  world_state.cc
  world_step.cc
)
target_include_directories(naowalk_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(naowalk_sim
  PUBLIC Eigen3::Eigen naowalk_sensor_model
  PRIVATE PkgConfig::ODE ${urdfdom_LIBRARIES} naowalk_config naowalk_warnings)
target_include_directories(naowalk_sim PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(naowalk_sim PRIVATE dIDEDOUBLE)

if(NAOWALK_WITH_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

naowalk_add_test(sim_robot_model_test SOURCES robot_model_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_world_test SOURCES world_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_world_state_test SOURCES world_state_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_ball_test SOURCES ball_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_self_collision_rule_test SOURCES self_collision_rule_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_sensor_model_test SOURCES sensor_model_test.cc LIBS naowalk_sensor_model)
naowalk_add_test(sim_beam_test SOURCES beam_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_world_config_test SOURCES world_config_test.cc LIBS naowalk_sim)
naowalk_add_test(sim_strict_yaml_test SOURCES strict_yaml_test.cc LIBS naowalk_config)
naowalk_add_test(sim_scene_from_pose_test SOURCES scene_from_pose_test.cc LIBS naowalk_sim)
if(NAOWALK_BUILD_TESTS)
  find_program(CHECK_URDF check_urdf)
  find_program(PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(CHECK_URDF AND PYTHON3)
    add_test(NAME sim_models_check_urdf_and_generator
             COMMAND bash ${PROJECT_SOURCE_DIR}/tools/scripts/check_models.sh
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endif()

if(NAOWALK_BUILD_BENCHMARKS)
  add_executable(sim_benchmark sim_benchmark.cc)
  target_link_libraries(sim_benchmark PRIVATE naowalk_sim benchmark::benchmark naowalk_warnings)
  target_compile_definitions(sim_benchmark PRIVATE NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
