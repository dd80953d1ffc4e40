// hilsim-model: simulate one vehicle preset open-loop and write a CSV of its
// state and sensor outputs (see src/sim/model_run.h for the options and the
// columns). Exit status: 0 done, 2 a bad argument or configuration, 1 an
// output that could not be written.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/data_dirs.h"
#include "sim/model_run.h"

namespace {

int fail(const std::string& what, int status) {
  std::fprintf(stderr, "hilsim-model: error: %s\n", what.c_str());
  if (status == 2) std::fputs("run 'hilsim-model --help' for the options\n", stderr);
  return status;
}

// replaces this process with the plotting script; returns only on failure
int exec_plot(const hilsim::sim::ModelRunOptions& o) {
  std::string script = hilsim::find_data_file("tools", "plot_model_run.py");
  if (script.empty())
    return fail("--plot: tools/plot_model_run.py not found in " + hilsim::describe_data_dirs("tools"), 1);
  std::string python = HILSIM_PYTHON, csv = o.out_path, out_flag = "--out", png = o.plot_path, title_flag = "--title",
              title = o.preset;
  std::vector<char*> args = {python.data(), script.data(),     csv.data(),   out_flag.data(),
                             png.data(),    title_flag.data(), title.data(), nullptr};
  execv(python.c_str(), args.data());
  return fail("--plot: cannot run " + python + ": " + std::strerror(errno), 1);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hilsim::sim;
  ModelRunOptions options;
  try {
    options = parse_model_run_args(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const ModelRunError& e) {
    return fail(e.what(), 2);
  }
  if (options.help) {
    std::fputs(model_run_usage().c_str(), stdout);
    return 0;
  }

  // output: a file or standard output
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!options.out_path.empty()) {
    file.open(options.out_path, std::ios::out | std::ios::trunc);
    if (!file) return fail("--out " + options.out_path + ": cannot open for writing: " + std::strerror(errno), 2);
    out = &file;
  }
  auto drop_output = [&] {
    if (!options.out_path.empty()) {
      file.close();
      std::remove(options.out_path.c_str());
    }
  };

  ModelRunResult result;
  try {
    result = run_model(options, *out);
  } catch (const ModelRunError& e) {
    drop_output();
    return fail(e.what(), 2);
  } catch (const hilsim::ConfigError& e) {
    drop_output();
    return fail(e.what(), 2);
  } catch (const std::exception& e) {
    drop_output();
    return fail(e.what(), 1);
  }
  out->flush();
  if (!*out)
    return fail("writing " + (options.out_path.empty() ? std::string("standard output") : options.out_path) + " failed",
                1);

  if (!options.out_path.empty()) {
    file.close();
    std::fprintf(stderr, "hilsim-model: %s, %llu steps, %zu rows -> %s\n", options.preset.c_str(),
                 static_cast<unsigned long long>(result.steps), result.rows, options.out_path.c_str());
  }
  if (!options.plot_path.empty()) return exec_plot(options);
  return 0;
}
