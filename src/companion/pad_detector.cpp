#include "companion/pad_detector.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace hilsim::companion {
namespace {

struct Ellipse {
  double u, v, a, b;  // centre, semi-axes (a >= b)
  double half_w, half_h, angle_rad;  // OpenCV's rotated rectangle: half_w along angle_rad
  double size() const { return std::sqrt(a * b); }
};

// the rings' edges as fractions of the pad's radius
constexpr double kEdges[5] = {0.2, 0.4, 0.6, 0.8, 1.0};

// Whether the bands between the edges have the pad's colours (black centre,
// then white, black, ...): the binary image sampled around ellipses of the
// outer one's shape at each band's middle radius. Returns the fraction of
// samples in the image that agree (-1 when none is in the image).
double band_agreement(const cv::Mat& binary, const Ellipse& outer, double outer_fraction) {
  int agree = 0, total = 0;
  const double c = std::cos(outer.angle_rad), s = std::sin(outer.angle_rad);
  for (int band = 0; band < 5; ++band) {
    const double k = (0.2 * band + 0.1) / outer_fraction;
    const bool black = band % 2 == 0;
    for (int i = 0; i < 24; ++i) {
      const double t = 2 * M_PI * i / 24;
      const double x = k * outer.half_w * std::cos(t), y = k * outer.half_h * std::sin(t);
      const int px = static_cast<int>(std::floor(outer.u + c * x - s * y));
      const int py = static_cast<int>(std::floor(outer.v + s * x + c * y));
      if (px < 0 || py < 0 || px >= binary.cols || py >= binary.rows) continue;
      ++total;
      agree += (binary.at<std::uint8_t>(py, px) == 0) == black ? 1 : 0;
    }
  }
  return total > 0 ? static_cast<double>(agree) / total : -1.0;
}

}  // namespace

struct PadDetector::Impl {
  cv::Mat grey, binary;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  std::vector<Ellipse> ellipses;
};

PadDetector::PadDetector(const PadDetectorConfig& config) : impl_(new Impl), config_(config) {}
PadDetector::~PadDetector() { delete impl_; }

PadDetection PadDetector::detect(const std::uint8_t* rgb, int width, int height, int stride,
                                 double expected_radius_px) {
  Impl& s = *impl_;
  const cv::Mat img(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb), static_cast<std::size_t>(stride));
  cv::cvtColor(img, s.grey, cv::COLOR_RGB2GRAY);
  const double otsu = cv::threshold(s.grey, s.binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  PadDetection d = detect_in_binary(width, height, expected_radius_px);
  if (d.found && d.confidence > 0.9) return d;
  // a third tone (the vehicle's shadow on the white rings) can pull Otsu's
  // threshold above it; black paint stays below half of it
  cv::threshold(s.grey, s.binary, 0.5 * otsu, 255, cv::THRESH_BINARY);
  const PadDetection d2 = detect_in_binary(width, height, expected_radius_px);
  return d2.confidence > d.confidence ? d2 : d;
}

PadDetection PadDetector::detect_in_binary(int width, int height, double expected_radius_px) {
  Impl& s = *impl_;
  s.contours.clear();
  s.hierarchy.clear();
  cv::findContours(s.binary, s.contours, s.hierarchy, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  s.ellipses.clear();
  for (const auto& c : s.contours) {
    if (static_cast<int>(c.size()) < config_.min_contour_points) continue;
    // an edge the image border cuts is not an ellipse
    const cv::Rect box = cv::boundingRect(c);
    if (box.x <= 0 || box.y <= 0 || box.x + box.width >= width || box.y + box.height >= height) continue;
    const cv::RotatedRect r = cv::fitEllipse(c);
    const double a = 0.5 * std::max(r.size.width, r.size.height), b = 0.5 * std::min(r.size.width, r.size.height);
    if (!(b > 1.5) || a / b > 6.0) continue;  // too small, or a sliver seen edge-on
    // a closed, elliptical contour: its length is close to the ellipse's perimeter
    const double perimeter = M_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));
    const double length = cv::arcLength(c, true);
    if (std::abs(length - perimeter) > 0.25 * perimeter) continue;
    // and it fills the ellipse: a disc merged with a shadow does not
    if (std::abs(cv::contourArea(c) - M_PI * a * b) > 0.06 * M_PI * a * b) continue;
    // OpenCV's pixel centres are at integers
    s.ellipses.push_back(
        {r.center.x + 0.5, r.center.y + 0.5, a, b, 0.5 * r.size.width, 0.5 * r.size.height, r.angle * M_PI / 180.0});
  }
  // the largest edge first: try each as the pad's rim, or as an inner edge
  std::sort(s.ellipses.begin(), s.ellipses.end(),
            [](const Ellipse& x, const Ellipse& y) { return x.size() > y.size(); });
  PadDetection best;
  const bool tracking = expected_radius_px > 0;
  for (std::size_t i = 0; i < s.ellipses.size(); ++i) {
    const Ellipse& outer = s.ellipses[i];
    // `outer` is edge k: the rim, or an inner edge when the rim is cut off
    // (down to the 0.6 edge; with an expected size, down to the centre disc)
    for (int k = 4; k >= (tracking ? 0 : 2); --k) {
      const double radius = outer.size() / kEdges[k];
      if (tracking && std::abs(radius - expected_radius_px) > config_.expected_tolerance * expected_radius_px) continue;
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
      if (n < (tracking ? config_.min_edges_tracking : config_.min_edges)) continue;
      // the colours between the edges must be the pad's: noise that happens
      // to nest in the rings' ratios does not have them
      if (band_agreement(s.binary, outer, kEdges[k]) < config_.min_band_agreement) continue;
      // of the edges whose whole ellipse lies in the image, how many matched
      int visible = 0;
      const double cu = su / n, cv_ = sv / n;
      for (int j = 0; j < 5; ++j) {
        const double ra = kEdges[j] * radius * outer.a / outer.size();
        if (cu - ra >= 0 && cu + ra <= width && cv_ - ra >= 0 && cv_ + ra <= height) ++visible;
      }
      const double seen = tracking ? static_cast<double>(n) / std::max(visible, n) : n / 5.0;
      const double confidence = seen * std::max(0.0, 1.0 - err / n / config_.ratio_tolerance * 0.5);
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
