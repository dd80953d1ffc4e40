# io: moves opaque byte frames between the process and UDP/TCP/serial peers
# over an epoll reactor; knows nothing of MAVLink.
hilsim_library(io
  SOURCES io_error.cpp clock.cpp pollable.cpp reactor.cpp event_notifier.cpp tx_queue.cpp
          socket_address.cpp endpoint.cpp stream_endpoint.cpp udp.cpp tcp.cpp serial.cpp endpoint_spec.cpp
          crash_report.cpp
  DEPS hilsim::common)
hilsim_tests(io
  SOURCES test/io_error_test.cpp test/clock_test.cpp test/pollable_test.cpp test/reactor_test.cpp
          test/event_notifier_test.cpp test/tx_queue_test.cpp test/socket_address_test.cpp
          test/endpoint_test.cpp test/stream_endpoint_test.cpp test/udp_test.cpp test/tcp_test.cpp
          test/serial_test.cpp test/endpoint_spec_test.cpp test/crash_report_test.cpp
  DEPS hilsim::io Threads::Threads util
  TIMEOUT 60)
