#include "common/data_dirs.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace hilsim {
namespace {

namespace fs = std::filesystem;

// a private share/hilsim root with one file in it
class DataDirsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hilsim_data_dirs_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "airframes");
    std::ofstream(root_ / "airframes" / "4001_x500.yaml") << "airframe: {}\n";
    const char* old = std::getenv("HILSIM_DATA_DIR");
    saved_ = old ? old : "";
    had_ = old != nullptr;
    ::setenv("HILSIM_DATA_DIR", ("/nonexistent/hilsim:" + root_.string()).c_str(), 1);
  }
  void TearDown() override {
    if (had_) {
      ::setenv("HILSIM_DATA_DIR", saved_.c_str(), 1);
    } else {
      ::unsetenv("HILSIM_DATA_DIR");
    }
    fs::remove_all(root_);
  }
  fs::path root_;
  std::string saved_;
  bool had_ = false;
};

TEST_F(DataDirsTest, EnvironmentRootsComeFirstThenThePrefixOfTheProgram) {
  const std::vector<std::string> roots = data_roots();
  ASSERT_GE(roots.size(), 3u);
  EXPECT_EQ(roots[0], "/nonexistent/hilsim");
  EXPECT_EQ(roots[1], root_.string());
  // the test binary's prefix: <dir of the binary>/../share/hilsim
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  EXPECT_EQ(roots[2], (exe.parent_path().parent_path() / "share" / "hilsim").string());
}

TEST_F(DataDirsTest, FindsFilesOnlyWhereTheyAre) {
  const std::vector<std::string> dirs = data_dirs("airframes");
  ASSERT_FALSE(dirs.empty());
  EXPECT_EQ(dirs[0], (root_ / "airframes").string());  // the missing root is skipped
  EXPECT_EQ(find_data_file("airframes", "4001_x500.yaml"), (root_ / "airframes" / "4001_x500.yaml").string());
  EXPECT_EQ(find_data_file("airframes", "missing.yaml"), "");
  EXPECT_EQ(find_data_file("worlds", "4001_x500.yaml"), "");
  EXPECT_NE(describe_data_dirs("worlds").find((root_ / "worlds").string()), std::string::npos);
}

TEST_F(DataDirsTest, UserDirectoriesComeBeforeTheShippedOnes) {
  ::setenv("HILSIM_TEST_PATH", "/a::/b:", 1);
  EXPECT_EQ(env_path_list("HILSIM_TEST_PATH"), (std::vector<std::string>{"/a", "/b"}));
  const std::vector<std::string> dirs = search_path("HILSIM_TEST_PATH", "airframes");
  ASSERT_GE(dirs.size(), 3u);
  EXPECT_EQ(dirs[0], "/a");
  EXPECT_EQ(dirs[1], "/b");
  EXPECT_EQ(dirs[2], (root_ / "airframes").string());
  ::unsetenv("HILSIM_TEST_PATH");
  EXPECT_TRUE(env_path_list("HILSIM_TEST_PATH").empty());
}

TEST_F(DataDirsTest, PluginDirectoriesAreTheUsersThenThePrefixesExistingAndCanonical) {
  const std::filesystem::path mine = root_ / "plugins";
  std::filesystem::create_directories(mine / "sub");
  const std::string list = (mine / "sub" / "..").string() + ":/no/such/dir";
  ::setenv("HILSIM_PLUGIN_PATH", list.c_str(), 1);
  const std::vector<std::string> dirs = plugin_dirs();
  ASSERT_FALSE(dirs.empty());
  EXPECT_EQ(dirs[0], std::filesystem::canonical(mine).string()) << "'..' resolved";
  for (const std::string& d : dirs) EXPECT_NE(d, "/no/such/dir") << "a missing directory is not a plug-in directory";
  ::unsetenv("HILSIM_PLUGIN_PATH");
  for (const std::string& d : plugin_dirs()) EXPECT_NE(d, dirs[0]);
}

}  // namespace
}  // namespace hilsim
