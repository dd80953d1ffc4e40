#include "io/crash_report.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <cstdlib>
#include <thread>

namespace hilsim::io {
namespace {

// gtest's death tests run each body in a child process and match its stderr

TEST(CrashReportDeathTest, ASegfaultSaysWhereAndDiesOfTheSameSignal) {
  EXPECT_EXIT(
      {
        install_crash_report("crash-test");
        raise(SIGSEGV);
      },
      ::testing::KilledBySignal(SIGSEGV), "crash-test: fatal signal 11 \\(SEGV\\) in thread '.*'; backtrace:\n.+");
}

TEST(CrashReportDeathTest, AnAbortOnAnotherThreadNamesThatThread) {
  // glibc's heap checks end in abort(): the thread that found the damage is named
  EXPECT_EXIT(
      {
        install_crash_report("crash-test");
        std::thread t([] {
          pthread_setname_np(pthread_self(), "hilsim-render");
          std::abort();
        });
        t.join();
      },
      ::testing::KilledBySignal(SIGABRT), "fatal signal 6 \\(ABRT\\) in thread 'hilsim-render'; backtrace:");
}

}  // namespace
}  // namespace hilsim::io
