// A libFuzzer target's LLVMFuzzerTestOneInput run without libFuzzer: the
// CI smoke run of every fuzz target (ctest -L fuzz), built with the normal
// compiler. It feeds the corpus files as they are, then --runs inputs made
// from them by seeded random mutations (bit flips, byte changes, inserts,
// deletes, repeats, splices, truncation), so a run is the same every time.
// A crash or an abort() in the target fails the test; an input that takes
// longer than --timeout seconds is a hang and fails it too. The long,
// coverage-guided runs are libFuzzer's (cmake --preset fuzz; docs/reliability.md).
//
//   TARGET_smoke [--runs N] [--seed S] [--max-len BYTES] [--timeout S] CORPUS_DIR_OR_FILE...
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

// bytes that matter to parsers: MAVLink magic, YAML/JSON punctuation, limits
constexpr std::uint8_t kInteresting[] = {0x00, 0x01, 0x7f, 0x80, 0xfd, 0xfe, 0xff, '{', '}', '[', ']',
                                         ':',  ',',  '-',  '"',  '\n', ' ',  '&',  '*', '!', '#', '.'};

void mutate(std::vector<std::uint8_t>& d, const std::vector<std::vector<std::uint8_t>>& corpus, Rng& rng,
            std::size_t max_len) {
  const int n = 1 + static_cast<int>(rng.below(8));
  for (int i = 0; i < n; ++i) {
    // the first byte often selects what the target parses: change it rarely
    const std::size_t from = d.size() > 1 && rng.below(10) != 0 ? 1 : 0;
    const std::size_t span = d.size() > from ? d.size() - from : 0;
    switch (rng.below(8)) {
      case 0:
        if (span) d[from + rng.below(span)] ^= static_cast<std::uint8_t>(1u << rng.below(8));
        break;
      case 1:
        if (span) d[from + rng.below(span)] = static_cast<std::uint8_t>(rng.next());
        break;
      case 2:
        if (span) d[from + rng.below(span)] = kInteresting[rng.below(sizeof kInteresting)];
        break;
      case 3:
        if (d.size() < max_len)
          d.insert(d.begin() + static_cast<std::ptrdiff_t>(from + rng.below(span + 1)),
                   kInteresting[rng.below(sizeof kInteresting)]);
        break;
      case 4:
        if (span) {
          const std::size_t at = from + rng.below(span);
          const std::size_t len = std::min<std::size_t>(1 + rng.below(16), d.size() - at);
          d.erase(d.begin() + static_cast<std::ptrdiff_t>(at), d.begin() + static_cast<std::ptrdiff_t>(at + len));
        }
        break;
      case 5:
        if (span && d.size() < max_len) {  // repeat a piece (deep nesting, long runs)
          const std::size_t at = from + rng.below(span);
          const std::size_t len = std::min<std::size_t>(1 + rng.below(32), d.size() - at);
          const std::vector<std::uint8_t> piece(d.begin() + static_cast<std::ptrdiff_t>(at),
                                                d.begin() + static_cast<std::ptrdiff_t>(at + len));
          const std::size_t times = 1 + rng.below(8);
          for (std::size_t k = 0; k < times && d.size() + piece.size() <= max_len; ++k)
            d.insert(d.begin() + static_cast<std::ptrdiff_t>(at), piece.begin(), piece.end());
        }
        break;
      case 6:
        if (!corpus.empty()) {  // splice in part of another input
          const std::vector<std::uint8_t>& o = corpus[rng.below(corpus.size())];
          if (!o.empty() && d.size() < max_len) {
            const std::size_t at = rng.below(o.size());
            const std::size_t len = std::min<std::size_t>({1 + rng.below(64), o.size() - at, max_len - d.size()});
            d.insert(d.begin() + static_cast<std::ptrdiff_t>(from + rng.below(span + 1)),
                     o.begin() + static_cast<std::ptrdiff_t>(at), o.begin() + static_cast<std::ptrdiff_t>(at + len));
          }
        }
        break;
      case 7:
        if (d.size() > 1) d.resize(1 + rng.below(d.size()));
        break;
    }
  }
}

// the input being run, for the crash handler to save (fuzz-smoke-crash.bin in the working directory)
const std::uint8_t* g_data = nullptr;
std::size_t g_size = 0;

void on_crash(int sig) {
  const int fd = ::open("fuzz-smoke-crash.bin", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    (void)!::write(fd, g_data, g_size);
    ::close(fd);
  }
  static const char msg[] = "fuzz smoke: the target crashed; the input is in fuzz-smoke-crash.bin\n";
  (void)!::write(2, msg, sizeof msg - 1);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void on_terminate() {
  try {
    if (std::exception_ptr e = std::current_exception()) std::rethrow_exception(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz smoke: uncaught exception: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "fuzz smoke: uncaught exception of an unknown type\n");
  }
  std::abort();
}

void on_alarm(int) {
  static const char msg[] = "fuzz smoke: an input ran past the timeout (a hang)\n";
  (void)!::write(2, msg, sizeof msg - 1);
  std::_Exit(3);
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 10000, timeout_s = 10;
  std::uint64_t seed = 1;
  std::size_t max_len = 4096;
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fuzz smoke: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs")
      runs = std::atol(value());
    else if (a == "--seed")
      seed = std::strtoull(value(), nullptr, 10);
    else if (a == "--max-len")
      max_len = static_cast<std::size_t>(std::atol(value()));
    else if (a == "--timeout")
      timeout_s = std::atol(value());
    else
      paths.push_back(a);
  }
  std::vector<std::vector<std::uint8_t>> corpus;
  for (const std::string& p : paths) {
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else if (std::filesystem::is_regular_file(p)) {
      files.emplace_back(p);
    } else {
      std::fprintf(stderr, "fuzz smoke: no corpus at '%s'\n", p.c_str());
      return 2;
    }
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  ::signal(SIGALRM, on_alarm);
  ::signal(SIGABRT, on_crash);
  ::signal(SIGSEGV, on_crash);
  ::signal(SIGBUS, on_crash);
  ::signal(SIGFPE, on_crash);
  std::set_terminate(on_terminate);
  std::size_t longest = 0;
  auto run_one = [&](const std::vector<std::uint8_t>& d) {
    g_data = d.data();
    g_size = d.size();
    ::alarm(static_cast<unsigned>(timeout_s));
    LLVMFuzzerTestOneInput(d.data(), d.size());
    ::alarm(0);
    longest = std::max(longest, d.size());
  };
  for (const auto& c : corpus) run_one(c);
  Rng rng{seed};
  std::vector<std::uint8_t> d;
  for (long r = 0; r < runs; ++r) {
    if (corpus.empty() || rng.below(16) == 0) {
      d.resize(rng.below(256));
      for (auto& b : d) b = static_cast<std::uint8_t>(rng.next());
    } else {
      d = corpus[rng.below(corpus.size())];
    }
    mutate(d, corpus, rng, max_len);
    run_one(d);
  }
  std::printf("fuzz smoke: %zu corpus inputs and %ld mutated ones (seed %llu, up to %zu bytes): no crash, no hang\n",
              corpus.size(), runs, static_cast<unsigned long long>(seed), longest);
  return 0;
}
