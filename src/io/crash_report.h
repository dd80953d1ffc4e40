#pragma once
// A crash says where it happened: a fatal signal (SIGSEGV, SIGBUS, SIGFPE,
// SIGILL, SIGABRT — glibc's heap checks end in abort()) prints the program,
// the signal, the thread's name and a backtrace to stderr, then the process
// dies of the same signal (exit status and core dump as without the handler).
// On the main thread the handler runs on a stack of its own, so even a stack
// overflow there is reported; other threads report on their own stack.
//
// Thread safety: install once, early in main(); the handler itself uses only
// async-signal-safe calls (write, backtrace_symbols_fd after one warm-up
// backtrace() at install time, which loads libgcc's unwinder).

namespace hilsim::io {

// `program` must outlive the process (a string literal)
void install_crash_report(const char* program);

}  // namespace hilsim::io
