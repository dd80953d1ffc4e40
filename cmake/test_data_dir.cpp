// Linked into every test binary: a test run by hand (not through ctest,
// which sets it) finds the build tree's share/hilsim as ctest's runs do.
// An HILSIM_DATA_DIR already set wins.
#include <cstdlib>

namespace {

struct UseBuildTreeData {
  UseBuildTreeData() { ::setenv("HILSIM_DATA_DIR", HILSIM_BUILD_DATA_DIR, 0); }
} use_build_tree_data;

}  // namespace
