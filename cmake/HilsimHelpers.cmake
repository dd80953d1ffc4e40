# Shared build settings and the two helpers every folder uses:
#   hilsim_library(NAME SOURCES ... DEPS ...)  -> target hilsim_NAME, alias hilsim::NAME
#   hilsim_tests(NAME SOURCES ... DEPS ...)    -> one gtest binary per library, cases discovered by ctest

add_library(hilsim_warnings INTERFACE)
target_compile_options(hilsim_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>
  $<$<BOOL:${HILSIM_WERROR}>:-Werror>)

if(HILSIM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(HILSIM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

function(hilsim_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(hilsim_${name} STATIC ${ARG_SOURCES})
  add_library(hilsim::${name} ALIAS hilsim_${name})
  target_include_directories(hilsim_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(hilsim_${name} PUBLIC ${ARG_DEPS} PRIVATE hilsim_warnings ${ARG_PRIVATE_DEPS})
endfunction()

function(hilsim_tests name)
  if(NOT HILSIM_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name}_test ${ARG_SOURCES})
  target_link_libraries(${name}_test PRIVATE ${ARG_DEPS} hilsim_warnings GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name}_test PRIVATE
    HILSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HILSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}_test DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${name} ENVIRONMENT "HILSIM_DATA_DIR=${HILSIM_BUILD_DATA_DIR}"
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()
