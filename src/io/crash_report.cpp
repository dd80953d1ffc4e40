#include "io/crash_report.h"

#include <execinfo.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>

namespace hilsim::io {
namespace {

const char* g_program = "hilsim";
constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
alignas(16) char g_alt_stack[64 * 1024];

void put(const char* s) {
  const std::size_t n = std::strlen(s);
  [[maybe_unused]] const ssize_t w = write(STDERR_FILENO, s, n);
}

extern "C" void on_fatal_signal(int sig, siginfo_t*, void*) {
  char thread[32] = "?";
  pthread_getname_np(pthread_self(), thread, sizeof thread);  // reads /proc only for other threads
  put("\n");
  put(g_program);
  put(": fatal signal ");
  char num[8];
  int i = 0, v = sig;
  do {
    num[i++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v > 0 && i < 7);
  for (int a = 0, b = i - 1; a < b; ++a, --b) {
    const char t = num[a];
    num[a] = num[b];
    num[b] = t;
  }
  num[i] = '\0';
  put(num);
  put(" (");
  put(sigabbrev_np(sig) ? sigabbrev_np(sig) : "?");
  put(") in thread '");
  put(thread);
  put("'; backtrace:\n");
  void* frames[64];
  const int n = backtrace(frames, 64);
  backtrace_symbols_fd(frames, n, STDERR_FILENO);
  // die of the same signal, as without this handler
  signal(sig, SIG_DFL);
  sigset_t unblock;
  sigemptyset(&unblock);
  sigaddset(&unblock, sig);
  pthread_sigmask(SIG_UNBLOCK, &unblock, nullptr);
  raise(sig);
}

}  // namespace

void install_crash_report(const char* program) {
  g_program = program;
  void* warm[2];
  backtrace(warm, 2);  // loads the unwinder now, not inside the handler
  stack_t ss{};
  ss.ss_sp = g_alt_stack;
  ss.ss_size = sizeof g_alt_stack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_sigaction = on_fatal_signal;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (const int s : kSignals) sigaction(s, &sa, nullptr);
}

}  // namespace hilsim::io
