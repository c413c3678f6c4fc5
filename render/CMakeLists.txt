# Off-screen rendering (DESIGN.md §7). Only `pkg-config osmesa` for GL: linking libGL too
# makes every GL call silently do nothing (shared/reference/rendering.md).
#
# Three parts (render/render_plugin.h says why):
#   quadsim_render_spec    no GL: cameras, the snapshot action, a run's summary.json for
#                          `quadsim render`; linked into quadsim
#   quadsim_render         the renderer (OSMesa, assimp, FreeType, libpng); linked only into
#                          the plugin and the render tests
#   quadsim_render_plugin  libquadsim_render.so, opened with dlopen by quadsim_render_loader
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

add_library(quadsim_render_spec camera.cc run_summary.cc sanitizer_hooks.cc snapshot.cc)
target_include_directories(quadsim_render_spec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_render_spec PUBLIC quadsim_engine PRIVATE nlohmann_json::nlohmann_json quadsim_warnings)
set_target_properties(quadsim_render_spec PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(quadsim_render
  log_frames.cc
  model.cc
  osmesa_context.cc
  png_writer.cc
  renderer.cc
  snapshotter.cc
  text_overlay.cc
)
target_link_libraries(quadsim_render
  PUBLIC quadsim_render_spec
  PRIVATE PkgConfig::OSMESA PkgConfig::ASSIMP PkgConfig::FREETYPE PkgConfig::LIBPNG quadsim_warnings)
set_target_properties(quadsim_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(quadsim_render_plugin MODULE plugin_entry.cc)
target_link_libraries(quadsim_render_plugin PRIVATE quadsim_render quadsim_warnings)
# Only the entry point is exported; the static code inside stays the plugin's own.
target_link_options(quadsim_render_plugin PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(quadsim_render_plugin PROPERTIES OUTPUT_NAME quadsim_render PREFIX lib
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS quadsim_render_plugin LIBRARY DESTINATION ${QUADSIM_INSTALL_PLUGINDIR})

add_library(quadsim_render_loader plugin_loader.cc)
target_link_libraries(quadsim_render_loader PUBLIC quadsim_render_spec PRIVATE ${CMAKE_DL_LIBS} quadsim_warnings)
target_compile_definitions(quadsim_render_loader PRIVATE
  QUADSIM_RENDER_PLUGIN_BUILT="$<TARGET_FILE:quadsim_render_plugin>"
  QUADSIM_RENDER_PLUGIN_FROM_EXE="${QUADSIM_PLUGIN_FROM_BINDIR}")
# Whatever links the loader (quadsim, the tests that run scenarios) gets the plugin built.
add_dependencies(quadsim_render_loader quadsim_render_plugin)
