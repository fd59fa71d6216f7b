# One helper builds every module folder as one target, with our warnings.
#
#   locstudio_add_library(NAME core SOURCES a.cpp b.cpp DEPS Eigen3::Eigen
#                         PRIVATE_DEPS yaml-cpp)
#
# creates target locstudio_<NAME> (alias locstudio::<NAME>) whose public
# include root is the repository root, so headers are included as
# "engine/core/pose.h".

# Our warnings on every build; errors only with LOCSTUDIO_WERROR (CI and
# scripts/build.sh), never for a user's or a packager's build, whose
# compiler may warn where ours does not.
function(locstudio_apply_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Wunused -Woverloaded-virtual -Wnull-dereference
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(LOCSTUDIO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # GCC 12 at -O3 (Release) reports -Wrestrict inside libstdc++'s string
  # concatenation (`":" + std::to_string(n)`, GCC bug 105329, fixed in 13)
  # and -Wmaybe-uninitialized on moved-from Expected/std::string temporaries
  # (GCC bug 105593 and its kin); both are false positives that -O2 and -O0
  # do not show; likewise -Wnull-dereference inside Eigen's evaluators of
  # dynamic-size expressions (the empty-matrix branch of Eigen::umeyama's
  # centring, unreachable). Off for that compiler and level only;
  # RelWithDebInfo and Debug keep them.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE
                           $<$<CONFIG:Release>:-Wno-restrict -Wno-maybe-uninitialized -Wno-null-dereference>)
  endif()
endfunction()

function(locstudio_apply_sanitizers target)
  if(LOCSTUDIO_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

function(locstudio_add_library NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target locstudio_${NAME})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(locstudio::${NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  locstudio_apply_warnings(${target})
  locstudio_apply_sanitizers(${target})
endfunction()

function(locstudio_add_executable NAME)
  cmake_parse_arguments(ARG "" "OUTPUT_NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_link_libraries(${NAME} PRIVATE ${ARG_DEPS})
  if(ARG_OUTPUT_NAME)
    set_target_properties(${NAME} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
  endif()
  set_target_properties(${NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  locstudio_apply_warnings(${NAME})
  locstudio_apply_sanitizers(${NAME})
endfunction()

# locstudio_add_test(NAME io_carmen SOURCES carmen_test.cpp DEPS locstudio::io)
function(locstudio_add_test NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  set(target test_${NAME})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gmock GTest::gtest_main locstudio::testing)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  locstudio_apply_warnings(${target})
  locstudio_apply_sanitizers(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LOCSTUDIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS "${ARG_LABELS}")
endfunction()
