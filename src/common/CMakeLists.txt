hilsim_library(common
  SOURCES config.cpp data_dirs.cpp
  DEPS yaml-cpp)
hilsim_tests(common
  SOURCES test/config_test.cpp test/spsc_queue_test.cpp test/mailbox_test.cpp test/stats_test.cpp test/data_dirs_test.cpp test/relaxed_counter_test.cpp test/seqlock_test.cpp
  DEPS hilsim::common Threads::Threads)
