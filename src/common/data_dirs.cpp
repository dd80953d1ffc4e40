#include "common/data_dirs.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace hilsim {

namespace fs = std::filesystem;

std::vector<std::string> env_path_list(const char* variable) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv(variable)) {
    std::stringstream in(env);
    std::string dir;
    while (std::getline(in, dir, ':')) {
      if (!dir.empty()) dirs.push_back(dir);
    }
  }
  return dirs;
}

std::vector<std::string> search_path(const char* variable, std::string_view kind) {
  std::vector<std::string> dirs = env_path_list(variable);
  for (std::string& d : data_dirs(kind)) dirs.push_back(std::move(d));
  return dirs;
}

std::vector<std::string> data_roots() {
  std::vector<std::string> roots = env_path_list("HILSIM_DATA_DIR");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.has_parent_path()) {
    roots.push_back((exe.parent_path().parent_path() / "share" / "hilsim").string());
  }
  return roots;
}

std::vector<std::string> data_dirs(std::string_view kind) {
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const std::string& root : data_roots()) {
    const fs::path dir = fs::path(root) / kind;
    if (fs::is_directory(dir, ec)) dirs.push_back(dir.string());
  }
  return dirs;
}

std::string find_data_file(std::string_view kind, std::string_view relative_path) {
  std::error_code ec;
  for (const std::string& dir : data_dirs(kind)) {
    const fs::path candidate = fs::path(dir) / relative_path;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return {};
}

std::string describe_data_dirs(std::string_view kind) {
  std::string out;
  for (const std::string& root : data_roots()) out += (out.empty() ? "" : ", ") + (fs::path(root) / kind).string();
  return out.empty() ? "(none: set HILSIM_DATA_DIR)" : out;
}

std::vector<std::string> plugin_dirs() {
  std::vector<std::string> candidates = env_path_list("HILSIM_PLUGIN_PATH");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.has_parent_path()) candidates.push_back((exe.parent_path().parent_path() / "lib" / "hilsim").string());
  std::vector<std::string> dirs;
  for (const std::string& c : candidates) {
    const fs::path d = fs::canonical(c, ec);
    if (!ec && fs::is_directory(d, ec)) dirs.push_back(d.string());
  }
  return dirs;
}

}  // namespace hilsim
