# engine/render: the Qt-free OpenGL 3.3 core renderer and the OSMesa context.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Freetype REQUIRED)
# Debian's fonts-dejavu-core; LOCSTUDIO_FONT overrides it at run time.
find_file(LOCSTUDIO_DEJAVU_SANS DejaVuSans.ttf
  PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/dejavu /usr/share/fonts/TTF
  NO_DEFAULT_PATH)
if(NOT LOCSTUDIO_DEJAVU_SANS)
  message(WARNING "DejaVuSans.ttf not found (Debian package fonts-dejavu-core): "
                  "text rendering needs LOCSTUDIO_FONT=/path/to/font.ttf at run time")
  set(LOCSTUDIO_DEJAVU_SANS "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
endif()

locstudio_add_library(render
  SOURCES
    gl_functions.cpp
    gl_program.cpp
    offscreen_context.cpp
    view.cpp
    render_scene.cpp
    draw_list.cpp
    scene_builder.cpp
    text.cpp
    grid_layer.cpp
    voxel_layer.cpp
    renderer.cpp
    render_to_image.cpp
    world_mesh.cpp
    camera_renderer.cpp
  DEPS locstudio::core locstudio::maps
  PRIVATE_DEPS PkgConfig::OSMESA Freetype::Freetype)
target_compile_definitions(locstudio_render PRIVATE
  LOCSTUDIO_DEFAULT_FONT_PATH="${LOCSTUDIO_DEJAVU_SANS}")
