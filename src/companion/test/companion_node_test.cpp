#include "companion/companion_node.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hilsim::companion {
namespace {

CompanionOptions parse(std::vector<const char*> args) {
  return parse_companion_options(static_cast<int>(args.size()), const_cast<char**>(args.data()));
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// what ROS's camera_calibration writes for a 640x480 camera
const char* kCameraInfo =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: down\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [415.69, 0, 320.5, 0, 415.7, 239.5, 0, 0, 1]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n"
    "  rows: 1\n"
    "  cols: 5\n"
    "  data: [0, 0, 0, 0, 0]\n";

TEST(CompanionOptions, IntrinsicsFromTheFramesAGivenPinholeAFileOrMavlink) {
  EXPECT_EQ(parse({}).intrinsics_from, CompanionOptions::IntrinsicsFrom::kFrames);
  CompanionOptions o = parse({"--intrinsics", "400,401,320,240"});
  EXPECT_EQ(o.intrinsics_from, CompanionOptions::IntrinsicsFrom::kGiven);
  EXPECT_EQ(o.intrinsics.fy, 401);
  EXPECT_EQ(o.intrinsics_width, 0);  // any frame size
  o = parse({"--intrinsics", "mavlink"});
  EXPECT_EQ(o.intrinsics_from, CompanionOptions::IntrinsicsFrom::kMavlink);
  EXPECT_EQ(o.camera_component, 100);
  EXPECT_EQ(parse({"--intrinsics", "mavlink:101"}).camera_component, 101);
  o = parse({"--intrinsics", write_file("down.yaml", kCameraInfo).c_str()});
  EXPECT_EQ(o.intrinsics_from, CompanionOptions::IntrinsicsFrom::kGiven);
  EXPECT_DOUBLE_EQ(o.intrinsics.fx, 415.69);
  EXPECT_DOUBLE_EQ(o.intrinsics.fy, 415.7);
  EXPECT_DOUBLE_EQ(o.intrinsics.cx, 320.5);
  EXPECT_DOUBLE_EQ(o.intrinsics.cy, 239.5);
  EXPECT_EQ(o.intrinsics_width, 640);
  EXPECT_EQ(o.intrinsics_height, 480);
}

void expect_error(const std::string& text, const std::string& names) {
  const std::string path = write_file("bad.yaml", text);
  try {
    int w = 0, h = 0;
    read_camera_info(path, &w, &h);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(CompanionOptions, ABadCameraInfoFileNamesTheFileAndTheKey) {
  std::string t = kCameraInfo;
  expect_error(t.substr(0, t.find("camera_matrix")), "camera_matrix");
  expect_error("image_height: 480\n" + t.substr(t.find("camera_name")), "image_width");
  std::string skewed = t;
  skewed.replace(skewed.find("415.69, 0,"), 10, "415.69, 3,");
  expect_error(skewed, "camera_matrix");
  std::string distorted = t;
  distorted.replace(distorted.find("[0, 0, 0, 0, 0]"), 15, "[-0.2, 0.05, 0, 0, 0]");
  expect_error(distorted, "distortion_coefficients");
  std::string word = t;
  word.replace(word.find("415.69"), 6, "fx");
  expect_error(word, "'fx' is not a number");
  expect_error("image_width: [640\n", ":");  // YAML syntax: file and line
  EXPECT_THROW(parse({"--intrinsics", "/nonexistent/down.yaml"}), std::invalid_argument);
  EXPECT_THROW(parse({"--intrinsics", "mavlink:0"}), std::invalid_argument);
  EXPECT_THROW(parse({"--intrinsics", "0,400,320,240"}), std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::companion
