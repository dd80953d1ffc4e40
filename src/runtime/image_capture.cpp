#include "runtime/image_capture.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <vector>

#include <exiv2/exiv2.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hilsim::runtime {
namespace {

// degrees -> "D/1 M/1 S*10000/10000" (EXIF's three rationals)
std::string dms(double deg) {
  deg = std::abs(deg);
  const long d = static_cast<long>(deg);
  const double m_full = (deg - static_cast<double>(d)) * 60.0;
  const long m = static_cast<long>(m_full);
  const long s = std::lround((m_full - static_cast<double>(m)) * 60.0 * 10000.0);
  return std::to_string(d) + "/1 " + std::to_string(m) + "/1 " + std::to_string(s) + "/10000";
}

double from_dms(const Exiv2::Exifdatum& v) {
  double out = 0, scale = 1;
  for (long i = 0; i < 3 && i < v.count(); ++i, scale *= 60.0) {
    const Exiv2::Rational r = v.toRational(i);
    if (r.second != 0) out += static_cast<double>(r.first) / r.second / scale;
  }
  return out;
}

double rational(const Exiv2::Exifdatum& v) {
  const Exiv2::Rational r = v.toRational(0);
  return r.second != 0 ? static_cast<double>(r.first) / r.second : 0.0;
}

void quiet_exiv2() {
  static std::once_flag once;
  std::call_once(once, [] { Exiv2::LogMsg::setLevel(Exiv2::LogMsg::error); });
}

}  // namespace

std::string capture_path(const std::string& dir, const std::string& vehicle, const std::string& camera,
                         std::int32_t index) {
  char num[16];
  std::snprintf(num, sizeof num, "%04d", index);
  return (std::filesystem::path(dir) / (vehicle + "_" + camera + "_" + num + ".jpg")).string();
}

void write_geotagged_jpeg(const std::string& path, const std::uint8_t* rgb, int width, int height, int quality,
                          const std::string& camera_name, const std::string& description, const Geotag& tag) {
  quiet_exiv2();
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw CaptureError("image capture: cannot make " + target.parent_path().string() + ": " + ec.message());
  cv::Mat bgr;
  cv::cvtColor(cv::Mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb)), bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> jpeg;
  if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw CaptureError("image capture: JPEG encoding failed for " + path);
  const std::string tmp = path + ".part";
  try {
    // exiv2 0.27 hands out std::auto_ptr: taken over at once
    std::unique_ptr<Exiv2::Image> image(
        Exiv2::ImageFactory::open(jpeg.data(), static_cast<long>(jpeg.size())).release());
    Exiv2::ExifData exif;
    exif["Exif.Image.Make"] = "hilsim";
    exif["Exif.Image.Model"] = camera_name;
    exif["Exif.Image.ImageDescription"] = description;
    const std::time_t secs = static_cast<std::time_t>(tag.utc_us / 1000000);
    std::tm utc{};
    gmtime_r(&secs, &utc);
    char when[32], date[16], hms[48];
    std::strftime(when, sizeof when, "%Y:%m:%d %H:%M:%S", &utc);
    std::strftime(date, sizeof date, "%Y:%m:%d", &utc);
    std::snprintf(hms, sizeof hms, "%d/1 %d/1 %d/1", utc.tm_hour, utc.tm_min, utc.tm_sec);
    exif["Exif.Photo.DateTimeOriginal"] = std::string(when);
    exif["Exif.Photo.PixelXDimension"] = static_cast<std::uint32_t>(width);
    exif["Exif.Photo.PixelYDimension"] = static_cast<std::uint32_t>(height);
    Exiv2::DataValue version(Exiv2::unsignedByte);
    version.read("2 3 0 0");
    exif.add(Exiv2::ExifKey("Exif.GPSInfo.GPSVersionID"), &version);
    exif["Exif.GPSInfo.GPSLatitudeRef"] = tag.lat_deg >= 0 ? "N" : "S";
    exif["Exif.GPSInfo.GPSLatitude"] = dms(tag.lat_deg);
    exif["Exif.GPSInfo.GPSLongitudeRef"] = tag.lon_deg >= 0 ? "E" : "W";
    exif["Exif.GPSInfo.GPSLongitude"] = dms(tag.lon_deg);
    Exiv2::DataValue alt_ref(Exiv2::unsignedByte);
    alt_ref.read(tag.alt_amsl_m >= 0 ? "0" : "1");  // 0: above sea level
    exif.add(Exiv2::ExifKey("Exif.GPSInfo.GPSAltitudeRef"), &alt_ref);
    exif["Exif.GPSInfo.GPSAltitude"] = std::to_string(std::lround(std::abs(tag.alt_amsl_m) * 1000.0)) + "/1000";
    exif["Exif.GPSInfo.GPSImgDirectionRef"] = "T";  // true North
    const double heading = std::fmod(std::fmod(tag.heading_deg, 360.0) + 360.0, 360.0);
    exif["Exif.GPSInfo.GPSImgDirection"] = std::to_string(std::lround(heading * 100.0)) + "/100";
    exif["Exif.GPSInfo.GPSTimeStamp"] = std::string(hms);
    exif["Exif.GPSInfo.GPSDateStamp"] = std::string(date);
    image->setExifData(exif);
    image->writeMetadata();
    Exiv2::BasicIo& io = image->io();
    io.seek(0, Exiv2::BasicIo::beg);
    const Exiv2::DataBuf buf = io.read(static_cast<long>(io.size()));
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(buf.pData_), buf.size_);
    out.close();
    if (!out) throw CaptureError("image capture: cannot write " + tmp + ": " + std::strerror(errno));
  } catch (const Exiv2::AnyError& e) {
    throw CaptureError("image capture: EXIF for " + path + ": " + e.what());
  }
  fs::rename(tmp, target, ec);
  if (ec) throw CaptureError("image capture: cannot rename " + tmp + " to " + path + ": " + ec.message());
}

std::optional<ReadGeotag> read_jpeg_geotag(const std::string& path) {
  quiet_exiv2();
  try {
    std::unique_ptr<Exiv2::Image> image(Exiv2::ImageFactory::open(path).release());
    image->readMetadata();
    const Exiv2::ExifData& exif = image->exifData();
    const auto lat = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSLatitude"));
    const auto lon = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSLongitude"));
    if (lat == exif.end() || lon == exif.end()) return std::nullopt;
    auto text = [&](const char* key) {
      const auto it = exif.findKey(Exiv2::ExifKey(key));
      return it == exif.end() ? std::string() : it->toString();
    };
    ReadGeotag g;
    g.lat_deg = from_dms(*lat) * (text("Exif.GPSInfo.GPSLatitudeRef") == "S" ? -1 : 1);
    g.lon_deg = from_dms(*lon) * (text("Exif.GPSInfo.GPSLongitudeRef") == "W" ? -1 : 1);
    const auto alt = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSAltitude"));
    if (alt != exif.end()) g.alt_amsl_m = rational(*alt) * (text("Exif.GPSInfo.GPSAltitudeRef") == "1" ? -1 : 1);
    const auto dir = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSImgDirection"));
    if (dir != exif.end()) g.heading_deg = rational(*dir);
    g.width = image->pixelWidth();
    g.height = image->pixelHeight();
    g.make = text("Exif.Image.Make");
    g.model = text("Exif.Image.Model");
    g.description = text("Exif.Image.ImageDescription");
    return g;
  } catch (const Exiv2::AnyError& e) {
    throw CaptureError("image capture: cannot read " + path + ": " + e.what());
  }
}

}  // namespace hilsim::runtime
