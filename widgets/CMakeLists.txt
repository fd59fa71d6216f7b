# widgets/: the Qt 6 libraries. plots (Qt Charts, also used headless by the
# batch tool's reports) and studio (the GUI's docks and views).
foreach(dir plots studio)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
