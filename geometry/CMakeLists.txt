# naowalk_geometry: header-only value types shared by walk/ and the controller seam (C++
# standard library only): Pose2d.
add_library(naowalk_geometry INTERFACE)
target_include_directories(naowalk_geometry INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:include>)

naowalk_add_test(geometry_pose2d_test SOURCES pose2d_test.cc LIBS naowalk_geometry)
