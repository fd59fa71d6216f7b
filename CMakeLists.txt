cmake_minimum_required(VERSION 3.25)
project(locstudio VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(LOCSTUDIO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOCSTUDIO_BUILD_TESTS "Build the test suite" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LocstudioHelpers)
include(LocstudioDependencies)

add_subdirectory(engine/core)
add_subdirectory(engine/sensors)
add_subdirectory(maps)
add_subdirectory(engine/render)
add_subdirectory(engine/io)
add_subdirectory(engine/eval)
add_subdirectory(engine/sim)
add_subdirectory(engine/pipeline)
if(TARGET locstudio_eval)  # until engine/eval lands
  add_subdirectory(app/batch)
endif()

if(LOCSTUDIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
