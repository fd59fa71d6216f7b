# engine/render: the Qt-free OpenGL 3.3 core renderer and the OSMesa context.
# Shaders and the font are compiled in from resources/ (locstudio::resources).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Freetype REQUIRED)
locstudio_add_library(render
  SOURCES
    gl_functions.cpp
    gl_program.cpp
    offscreen_context.cpp
    view.cpp
    render_scene.cpp
    draw_list.cpp
    scene_builder.cpp
    overlay_placement.cpp
    text.cpp
    grid_layer.cpp
    voxel_layer.cpp
    octomap_scene.cpp
    renderer.cpp
    render_to_image.cpp
    world_mesh.cpp
    camera_renderer.cpp
    person_mesh.cpp
    image_canvas.cpp
  DEPS locstudio::core locstudio::maps locstudio::plot
  PRIVATE_DEPS PkgConfig::OSMESA Freetype::Freetype locstudio::resources)
