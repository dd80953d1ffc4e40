#include "companion/pad_detector.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace hilsim::companion {
namespace {

struct Ellipse {
  double u, v, a, b;  // centre, semi-axes (a >= b)
  double size() const { return std::sqrt(a * b); }
};

// the rings' edges as fractions of the pad's radius
constexpr double kEdges[5] = {0.2, 0.4, 0.6, 0.8, 1.0};

}  // namespace

struct PadDetector::Impl {
  cv::Mat grey, binary;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  std::vector<Ellipse> ellipses;
};

PadDetector::PadDetector(const PadDetectorConfig& config) : impl_(new Impl), config_(config) {}
PadDetector::~PadDetector() { delete impl_; }

PadDetection PadDetector::detect(const std::uint8_t* rgb, int width, int height, int stride) {
  Impl& s = *impl_;
  const cv::Mat img(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb), static_cast<std::size_t>(stride));
  cv::cvtColor(img, s.grey, cv::COLOR_RGB2GRAY);
  cv::threshold(s.grey, s.binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  s.contours.clear();
  s.hierarchy.clear();
  cv::findContours(s.binary, s.contours, s.hierarchy, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  s.ellipses.clear();
  for (const auto& c : s.contours) {
    if (static_cast<int>(c.size()) < config_.min_contour_points) continue;
    const cv::RotatedRect r = cv::fitEllipse(c);
    const double a = 0.5 * std::max(r.size.width, r.size.height), b = 0.5 * std::min(r.size.width, r.size.height);
    if (!(b > 1.5) || a / b > 6.0) continue;  // too small, or a sliver seen edge-on
    // a closed, elliptical contour: its length is close to the ellipse's perimeter
    const double perimeter = M_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));
    const double length = cv::arcLength(c, true);
    if (std::abs(length - perimeter) > 0.25 * perimeter) continue;
    s.ellipses.push_back({r.center.x + 0.5, r.center.y + 0.5, a, b});  // OpenCV's pixel centres are at integers
  }
  // the largest edge first: try each as the pad's rim, or as an inner edge
  std::sort(s.ellipses.begin(), s.ellipses.end(),
            [](const Ellipse& x, const Ellipse& y) { return x.size() > y.size(); });
  PadDetection best;
  for (std::size_t i = 0; i < s.ellipses.size(); ++i) {
    const Ellipse& outer = s.ellipses[i];
    for (int k = 4; k >= 2; --k) {  // `outer` is edge k (the rim, or the 0.8 / 0.6 edge when the rim is cut off)
      const double radius = outer.size() / kEdges[k];
      bool matched[5] = {};
      double su = 0, sv = 0, err = 0;
      int n = 0;
      for (const Ellipse& e : s.ellipses) {
        const double tol = config_.centre_tolerance_px + 0.02 * outer.size();
        if (std::hypot(e.u - outer.u, e.v - outer.v) > tol) continue;
        for (int j = 0; j < 5; ++j) {
          const double want = kEdges[j] * radius;
          const double rel = std::abs(e.size() - want) / want;
          if (!matched[j] && rel < config_.ratio_tolerance) {
            matched[j] = true;
            su += e.u;
            sv += e.v;
            err += rel;
            ++n;
            break;
          }
        }
      }
      if (n < config_.min_edges) continue;
      const double confidence = (n / 5.0) * std::max(0.0, 1.0 - err / n / config_.ratio_tolerance * 0.5);
      if (confidence <= best.confidence) continue;
      best.found = true;
      best.u = su / n;
      best.v = sv / n;
      best.edges = n;
      best.confidence = confidence;
      best.outer_a_px = outer.a / kEdges[k];
      best.outer_b_px = outer.b / kEdges[k];
    }
  }
  return best;
}

}  // namespace hilsim::companion
