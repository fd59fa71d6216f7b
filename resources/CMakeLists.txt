# resources/: files the programs carry inside them.
#   shaders/  GLSL of engine/render        -> locstudio::resources (bytes)
#   fonts/    DejaVu Sans + its licence    -> locstudio::resources (bytes)
#   icons/    the studio's tool icons      -> Qt resources of locstudio::studio
#             (widgets/studio/CMakeLists.txt, :/icons/<name>.svg)
#
# locstudio::resources has no dependency at all: the bytes are generated
# into a .cpp at build time (cmake/embed_resources.cmake; no xxd).
set(LOCSTUDIO_EMBEDDED_FILES
  shaders/triangles.vert
  shaders/lines.vert
  shaders/color.frag
  shaders/grid.vert
  shaders/grid.frag
  shaders/voxel.vert
  shaders/voxel.frag
  shaders/text.vert
  shaders/text.frag
  shaders/camera_world.vert
  shaders/camera_world.frag
  shaders/camera_person.vert
  shaders/camera_person.frag
  fonts/DejaVuSans.ttf)
set(inputs "")
foreach(f IN LISTS LOCSTUDIO_EMBEDDED_FILES)
  list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
list(JOIN LOCSTUDIO_EMBEDDED_FILES "|" files_arg)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/embedded_resources.cpp)
add_custom_command(
  OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -DBASE=${CMAKE_CURRENT_SOURCE_DIR} -DFILES=${files_arg}
          -DOUTPUT=${generated} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_resources.cmake
  DEPENDS ${inputs} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_resources.cmake
  COMMENT "Embedding resources/ (shaders, font)"
  VERBATIM)
locstudio_add_library(resources SOURCES ${generated})
