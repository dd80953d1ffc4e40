#include "autopilot/parameters.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace hilsim::autopilot {
namespace {

ParameterSet make_set() {
  ParameterSet set;
  set.add("MC_ROLL_P", 6.5f, ParamType::kReal32, 0.0f, 12.0f, "roll P");
  set.add("COM_ARM_WO_GPS", 0.0f, ParamType::kInt32, 0.0f, 1.0f, "arm without GPS");
  return set;
}

TEST(ParameterSetTest, DeclaresInOrderAndFindsByName) {
  ParameterSet set = make_set();
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set.at(0).name, "MC_ROLL_P");
  EXPECT_EQ(set.at(1).type, ParamType::kInt32);
  EXPECT_EQ(set.index_of("COM_ARM_WO_GPS"), 1);
  EXPECT_EQ(set.index_of("NOPE"), -1);
  EXPECT_EQ(set.find("NOPE"), nullptr);
  EXPECT_FLOAT_EQ(set.get("MC_ROLL_P"), 6.5f);
  EXPECT_THROW(set.get("NOPE"), std::out_of_range);
}

TEST(ParameterSetTest, RejectsBadDeclarations) {
  ParameterSet set = make_set();
  EXPECT_THROW(set.add("MC_ROLL_P", 1.0f, ParamType::kReal32, 0.0f, 2.0f, ""), std::invalid_argument);
  EXPECT_THROW(set.add("A_NAME_LONGER_THAN_16", 1.0f, ParamType::kReal32, 0.0f, 2.0f, ""), std::invalid_argument);
  EXPECT_THROW(set.add("X", 3.0f, ParamType::kReal32, 0.0f, 2.0f, ""), std::invalid_argument);
  EXPECT_THROW(set.add("Y", 0.5f, ParamType::kInt32, 0.0f, 2.0f, ""), std::invalid_argument);
}

TEST(ParameterSetTest, SetValidatesRangeTypeAndName) {
  ParameterSet set = make_set();
  std::string error;
  EXPECT_FALSE(set.set("MC_ROLL_P", 50.0, &error));
  EXPECT_NE(error.find("MC_ROLL_P"), std::string::npos);
  EXPECT_NE(error.find("outside [0, 12]"), std::string::npos);
  EXPECT_FLOAT_EQ(set.get("MC_ROLL_P"), 6.5f);
  EXPECT_FALSE(set.set("COM_ARM_WO_GPS", 0.5, &error));
  EXPECT_NE(error.find("not an integer"), std::string::npos);
  EXPECT_FALSE(set.set("UNKNOWN", 1.0, &error));
  EXPECT_NE(error.find("unknown parameter"), std::string::npos);
  EXPECT_FALSE(set.set("MC_ROLL_P", std::nan(""), &error));
  EXPECT_TRUE(set.set("MC_ROLL_P", 7.25, &error));
  EXPECT_FLOAT_EQ(set.get("MC_ROLL_P"), 7.25f);
}

TEST(ParameterSetTest, CallbacksSeeChangesOnly) {
  ParameterSet set = make_set();
  int calls = 0;
  std::string last;
  set.on_change([&](const Parameter& p) {
    ++calls;
    last = p.name;
  });
  EXPECT_TRUE(set.set("MC_ROLL_P", 6.5));  // unchanged
  EXPECT_EQ(calls, 0);
  EXPECT_TRUE(set.set("COM_ARM_WO_GPS", 1));
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(last, "COM_ARM_WO_GPS");
  set.reset_to_defaults();
  EXPECT_EQ(calls, 2);
  EXPECT_FLOAT_EQ(set.get("COM_ARM_WO_GPS"), 0.0f);
}

TEST(ParameterSetTest, FileRoundTripAndErrorsNameTheLine) {
  ParameterSet set = make_set();
  ASSERT_TRUE(set.set("MC_ROLL_P", 4.5));
  ASSERT_TRUE(set.set("COM_ARM_WO_GPS", 1));
  const std::string path = std::string(HILSIM_BINARY_DIR) + "/autopilot_params_test.txt";
  set.save_file(path);
  ParameterSet other = make_set();
  other.load_file(path);
  EXPECT_FLOAT_EQ(other.get("MC_ROLL_P"), 4.5f);
  EXPECT_FLOAT_EQ(other.get("COM_ARM_WO_GPS"), 1.0f);
  std::remove(path.c_str());

  try {
    other.load_string("# comment\nMC_ROLL_P 3\nMC_ROLL_P 99\n", "p.txt");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("p.txt:3: MC_ROLL_P"), std::string::npos) << e.what();
  }
  EXPECT_THROW(other.load_string("MC_ROLL_P abc\n"), std::runtime_error);
  EXPECT_THROW(other.load_string("MC_ROLL_P 1 2\n"), std::runtime_error);
  EXPECT_THROW(other.load_string("NOT_A_PARAM 1\n"), std::runtime_error);
  EXPECT_THROW(other.load_file("/nonexistent/params.txt"), std::runtime_error);
}

// saving is write-beside-and-rename: a save that cannot finish leaves the old
// file as it was and no temporary behind
TEST(ParameterSetTest, AFailedSaveLeavesTheOldFileWhole) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(HILSIM_BINARY_DIR) / "autopilot_params_atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ParameterSet set = make_set();
  ASSERT_TRUE(set.set("MC_ROLL_P", 4.5));
  const std::string path = (dir / "p.params").string();
  set.save_file(path);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  ASSERT_TRUE(set.set("MC_ROLL_P", 5.5));
  set.save_file(path);  // replaces it
  ParameterSet back = make_set();
  back.load_file(path);
  EXPECT_FLOAT_EQ(back.get("MC_ROLL_P"), 5.5f);
  // a directory in the way of the rename: the save fails, says why, and cleans up
  const std::string blocked = (dir / "blocked").string();
  fs::create_directories(fs::path(blocked) / "inside");
  try {
    set.save_file(blocked);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot replace the parameter file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(blocked + ".tmp"));
  EXPECT_TRUE(fs::is_directory(blocked));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hilsim::autopilot
