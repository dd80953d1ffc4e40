# MAVLink codec: frames, stream parser, serializer, signing, message table and
# typed messages generated from definitions/hilsim.xml. No sockets, threads or clocks.

find_package(Python3 REQUIRED COMPONENTS Interpreter)

# typed messages: tools/mavgen/mavgen.py turns the XML into mavlink/messages.h in the build tree
set(MAVLINK_GEN_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
set(MAVLINK_MESSAGES_H ${MAVLINK_GEN_INCLUDE}/mavlink/messages.h)
set(MAVLINK_XML ${CMAKE_CURRENT_SOURCE_DIR}/definitions/hilsim.xml)
set(MAVGEN ${PROJECT_SOURCE_DIR}/tools/mavgen/mavgen.py)
add_custom_command(
  OUTPUT ${MAVLINK_MESSAGES_H}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MAVLINK_GEN_INCLUDE}/mavlink
  COMMAND Python3::Interpreter ${MAVGEN} --xml ${MAVLINK_XML} --out ${MAVLINK_MESSAGES_H}
  DEPENDS ${MAVGEN} ${MAVLINK_XML}
  COMMENT "mavgen: mavlink/messages.h from definitions/hilsim.xml"
  VERBATIM)
add_custom_target(hilsim_mavlink_messages DEPENDS ${MAVLINK_MESSAGES_H})

hilsim_library(mavlink
  SOURCES frame.cpp message_table.cpp parser.cpp sequence_tracker.cpp encoder.cpp signing.cpp
          ${MAVLINK_MESSAGES_H}
  DEPS hilsim::common OpenSSL::Crypto)
target_include_directories(hilsim_mavlink PUBLIC ${MAVLINK_GEN_INCLUDE})
add_dependencies(hilsim_mavlink hilsim_mavlink_messages)

if(HILSIM_BUILD_TESTS)
  find_package(nlohmann_json 3 REQUIRED)
  find_program(HILSIM_NODE_EXECUTABLE node)
  hilsim_tests(mavlink
    SOURCES test/crc_test.cpp test/wire_test.cpp test/frame_test.cpp test/message_table_test.cpp test/enums_test.cpp
            test/parser_test.cpp test/sequence_tracker_test.cpp test/encoder_test.cpp
            test/signing_test.cpp test/messages_test.cpp test/parser_robustness_test.cpp
            test/node_crosscheck_test.cpp
    DEPS hilsim::mavlink hilsim::math nlohmann_json::nlohmann_json)
  if(TARGET mavlink_test)
    # the node cross-check fails (never skips) when node or test/node/node_modules is missing
    target_compile_definitions(mavlink_test PRIVATE
      HILSIM_NODE_EXECUTABLE="$<IF:$<BOOL:${HILSIM_NODE_EXECUTABLE}>,${HILSIM_NODE_EXECUTABLE},node>")
  endif()
endif()

# libFuzzer target, clang only: cmake --preset fuzz
hilsim_fuzz(mavlink_parser_fuzz SOURCE fuzz/parser_fuzz.cpp LIBRARY mavlink CORPUS fuzz/corpus RUNS 1000000)
