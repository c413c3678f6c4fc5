# Off-screen rendering (DESIGN.md §7). Only `pkg-config osmesa` for GL: linking libGL too
# makes every GL call silently do nothing (shared/reference/rendering.md).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

add_library(quadsim_render
  camera.cc
  log_frames.cc
  model.cc
  osmesa_context.cc
  png_writer.cc
  renderer.cc
  snapshot.cc
  text_overlay.cc
)
target_include_directories(quadsim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_render
  PUBLIC quadsim_engine
  PRIVATE PkgConfig::OSMESA PkgConfig::ASSIMP PkgConfig::FREETYPE PkgConfig::LIBPNG quadsim_warnings)
