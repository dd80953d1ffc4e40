# Shared build settings and the two helpers every folder uses:
#   hilsim_library(NAME SOURCES ... DEPS ...)  -> target hilsim_NAME, alias hilsim::NAME
#   hilsim_tests(NAME SOURCES ... DEPS ...)    -> one gtest binary per library, cases discovered by ctest

add_library(hilsim_warnings INTERFACE)
target_compile_options(hilsim_warnings INTERFACE
  # -Wconversion (GCC's: narrowing and int -> floating point; not sign changes) finds the truncations that
  # bite in wire formats and time arithmetic; clang's -Wconversion also means -Wsign-conversion, so GCC only
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wconversion>>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>
  $<$<BOOL:${HILSIM_WERROR}>:-Werror>)

if(HILSIM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(HILSIM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Layering is enforced by include roots: each library's folder src/NAME is
# reachable only as build/include/NAME/NAME (a link), and that root is a
# PUBLIC include directory of hilsim_NAME alone. So "sim/vehicle.h" resolves
# only in targets that link hilsim::sim, directly or through a PUBLIC
# dependency; an include that breaks the layer diagram fails to compile.
# A second library in the same folder (autopilot_node in src/autopilot)
# shares the folder's root through its dependency on the folder's library.
function(hilsim_include_root name)
  set(root ${PROJECT_BINARY_DIR}/include/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${name} ${root}/${name} SYMBOLIC)
  set(HILSIM_INCLUDE_ROOT_${name} ${root} PARENT_SCOPE)
endfunction()

function(hilsim_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(hilsim_${name} STATIC ${ARG_SOURCES})
  add_library(hilsim::${name} ALIAS hilsim_${name})
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(folder STREQUAL name)
    hilsim_include_root(${name})
    target_include_directories(hilsim_${name} PUBLIC $<BUILD_INTERFACE:${HILSIM_INCLUDE_ROOT_${name}}>)
  endif()
  target_link_libraries(hilsim_${name} PUBLIC ${ARG_DEPS} PRIVATE hilsim_warnings ${ARG_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY HILSIM_LIBRARIES ${name})
endfunction()

# Writes build/layers.txt: "lib: dep dep ..." for every hilsim library, its
# direct hilsim dependencies as the build has them (checked against
# docs/architecture.md by tools/check_layers.py, ctest layers.match_docs).
function(hilsim_write_layers)
  get_property(libs GLOBAL PROPERTY HILSIM_LIBRARIES)
  set(text "")
  foreach(lib ${libs})
    get_target_property(links hilsim_${lib} LINK_LIBRARIES)
    set(deps "")
    foreach(l ${links})
      if(l MATCHES "^hilsim::(.+)$")
        list(APPEND deps ${CMAKE_MATCH_1})
      endif()
    endforeach()
    list(SORT deps)
    list(REMOVE_DUPLICATES deps)
    list(JOIN deps " " deps_text)
    string(APPEND text "${lib}: ${deps_text}\n")
  endforeach()
  file(WRITE ${PROJECT_BINARY_DIR}/layers.txt "${text}")
endfunction()

function(hilsim_tests name)
  if(NOT HILSIM_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name}_test ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/test_data_dir.cpp)
  target_link_libraries(${name}_test PRIVATE ${ARG_DEPS} hilsim_warnings GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name}_test PRIVATE
    HILSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HILSIM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    HILSIM_BUILD_DATA_DIR="${HILSIM_BUILD_DATA_DIR}")
  gtest_discover_tests(${name}_test DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${name} ENVIRONMENT "HILSIM_DATA_DIR=${HILSIM_BUILD_DATA_DIR}"
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

# hilsim_fuzz(<target> SOURCE <file> LIBRARY <library under test> [CORPUS <dir>] [RUNS <n>])
# A libFuzzer target (cmake --preset fuzz, clang only): coverage
# instrumentation in the library under test, the fuzzer runtime and ASan
# only in the target. In every other build with tests, the same source is
# linked with tools/fuzz/smoke_main.cpp into <target>_smoke and run by ctest
# as fuzz_smoke.<target> (label fuzz): the corpus, then RUNS seeded mutations
# of it (default 20000) -- seconds, in CI.
function(hilsim_fuzz target)
  cmake_parse_arguments(F "" "SOURCE;LIBRARY;CORPUS;RUNS" "" ${ARGN})
  if(NOT HILSIM_BUILD_FUZZ)
    if(HILSIM_BUILD_TESTS)
      add_executable(${target}_smoke ${F_SOURCE} ${PROJECT_SOURCE_DIR}/tools/fuzz/smoke_main.cpp)
      target_link_libraries(${target}_smoke PRIVATE hilsim::${F_LIBRARY} hilsim_warnings)
      target_compile_definitions(${target}_smoke PRIVATE HILSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      if(NOT F_RUNS)
        set(F_RUNS 20000)
      endif()
      set(corpus)
      if(F_CORPUS)
        set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/${F_CORPUS})
      endif()
      add_test(NAME fuzz_smoke.${target} COMMAND ${target}_smoke --runs ${F_RUNS} ${corpus})
      set_tests_properties(fuzz_smoke.${target} PROPERTIES LABELS fuzz TIMEOUT 300)
    endif()
    return()
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(STATUS "HILSIM_BUILD_FUZZ needs clang; skipping ${target}")
    return()
  endif()
  target_compile_options(hilsim_${F_LIBRARY} PRIVATE -fsanitize=fuzzer-no-link)
  add_executable(${target} ${F_SOURCE})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(${target} PRIVATE hilsim::${F_LIBRARY} hilsim_warnings)
  target_compile_definitions(${target} PRIVATE HILSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
