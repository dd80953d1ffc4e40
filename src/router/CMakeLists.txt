hilsim_library(router
  SOURCES filter.cpp router.cpp endpoint_link.cpp mavlink_endpoint.cpp tlog.cpp route_command.cpp link_impairment.cpp link_signing.cpp
  DEPS hilsim::mavlink hilsim::io hilsim::common)
hilsim_tests(router
  SOURCES test/filter_test.cpp test/router_test.cpp test/tlog_test.cpp test/endpoint_link_test.cpp test/mavlink_endpoint_test.cpp
          test/route_command_test.cpp test/link_impairment_test.cpp test/link_signing_test.cpp
  DEPS hilsim::router util)
# libFuzzer target, clang only: cmake --preset fuzz; and its CI smoke run (fuzz_smoke.router_fuzz)
hilsim_fuzz(router_fuzz SOURCE fuzz/router_fuzz.cpp LIBRARY router CORPUS fuzz/corpus RUNS 200000)
