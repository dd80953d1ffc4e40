#pragma once
// Images a simulated camera takes on MAV_CMD_IMAGE_START_CAPTURE, as a real
// MAVLink camera stores them: JPEG files with the position in their EXIF GPS
// tags (what photogrammetry tools and QGroundControl's geotagging read), so
// a survey flown in hilsim gives the same kind of files a real one does.
//
// EXIF written (exiv2): Make "hilsim", Model the camera's name,
// DateTimeOriginal, ImageDescription "VEHICLE/CAMERA image N at sim time
// T s", GPSLatitude/Longitude (+ Ref), GPSAltitude (+ Ref, above mean sea
// level) and GPSImgDirection (the optical axis's heading from true North).
//
// Thread safety: pure functions over the file system; call from any thread.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/time.h"

namespace hilsim::runtime {

// where and when an image was taken
struct Geotag {
  double lat_deg = 0, lon_deg = 0, alt_amsl_m = 0;
  double heading_deg = 0;  // the optical axis's direction, clockwise from true North
  TimeNs sim_time_ns = 0;
  std::int64_t utc_us = 0;  // wall clock of the capture (CLOCK_REALTIME)
};

class CaptureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// dir/VEHICLE_CAMERA_NNNN.jpg (index from 0, four digits or more)
std::string capture_path(const std::string& dir, const std::string& vehicle, const std::string& camera,
                         std::int32_t index);

// RGB8 pixels (top row first) -> a JPEG at `path` with the geotag; the
// directory is made when missing; the file appears whole (written beside it,
// then renamed). Throws CaptureError naming the path and what failed.
void write_geotagged_jpeg(const std::string& path, const std::uint8_t* rgb, int width, int height, int quality,
                          const std::string& camera_name, const std::string& description, const Geotag& tag);

// the geotag of a JPEG written above (or any JPEG with EXIF GPS tags);
// nullopt when the file has none; throws CaptureError when it cannot be read
struct ReadGeotag {
  double lat_deg = 0, lon_deg = 0, alt_amsl_m = 0, heading_deg = 0;
  int width = 0, height = 0;
  std::string make, model, description;
};
std::optional<ReadGeotag> read_jpeg_geotag(const std::string& path);

}  // namespace hilsim::runtime
