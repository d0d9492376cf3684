# naowalk_render: OSMesa off-screen renderer of sim::SceneSnapshot, PNG and video writers.
# Optional: built only when OSMesa and libpng are found. Other directories test for it with
# `if(TARGET naowalk_render)`; NAOWALK_HAVE_RENDER says the same in the parent scope.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
find_package(PNG QUIET)

if(NOT OSMESA_FOUND OR NOT PNG_FOUND)
  message(STATUS "naowalk_render: skipped (OSMesa found: ${OSMESA_FOUND}, libpng found: ${PNG_FOUND})")
  set(NAOWALK_HAVE_RENDER OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "naowalk_render: OSMesa ${OSMESA_VERSION}, libpng ${PNG_VERSION_STRING}")
set(NAOWALK_HAVE_RENDER ON PARENT_SCOPE)

add_library(naowalk_render
  camera.cc
  render_options.cc
  font.cc
  image.cc
  renderer.cc
  video_writer.cc
)
target_include_directories(naowalk_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(naowalk_render PRIVATE PkgConfig::OSMESA PNG::PNG naowalk_warnings)

naowalk_add_test(render_options_test SOURCES options_test.cc LIBS naowalk_render)
naowalk_add_test(render_renderer_test SOURCES renderer_test.cc LIBS naowalk_render)
naowalk_add_test(render_image_test SOURCES image_test.cc LIBS naowalk_render PNG::PNG)
naowalk_add_test(render_video_writer_test SOURCES video_writer_test.cc LIBS naowalk_render)

if(NAOWALK_BUILD_BENCHMARKS)
  add_executable(render_benchmark render_benchmark.cc)
  target_link_libraries(render_benchmark PRIVATE naowalk_render benchmark::benchmark
    benchmark::benchmark_main naowalk_warnings)
endif()
