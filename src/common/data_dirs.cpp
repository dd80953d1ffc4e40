#include "common/data_dirs.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace hilsim {

namespace fs = std::filesystem;

std::vector<std::string> data_roots() {
  std::vector<std::string> roots;
  if (const char* env = std::getenv("HILSIM_DATA_DIR")) {
    std::stringstream in(env);
    std::string dir;
    while (std::getline(in, dir, ':')) {
      if (!dir.empty()) roots.push_back(dir);
    }
  }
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

}  // namespace hilsim
