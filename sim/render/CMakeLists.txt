# naowalk_render: OSMesa off-screen renderer of sim::SceneSnapshot, PNG and video writers.
# Optional: built only when OSMesa and libpng are found. Other directories test for it with
# `if(TARGET naowalk_render)` (targets are global); NAOWALK_HAVE_RENDER says the same in the
# scope of sim/CMakeLists.txt only.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
find_package(PNG QUIET)

if(NOT OSMESA_FOUND OR NOT PNG_FOUND)
  set(_missing "")
  if(NOT OSMESA_FOUND)
    list(APPEND _missing "OSMesa (pkg-config osmesa, Debian libosmesa6-dev)")
  endif()
  if(NOT PNG_FOUND)
    list(APPEND _missing "libpng (Debian libpng-dev)")
  endif()
  list(JOIN _missing ", " _missing)
  message(STATUS "naowalk_render: skipped, not found: ${_missing}")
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
