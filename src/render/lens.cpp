#include "render/lens.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace hilsim::render {

LensRemap make_lens_remap(const CameraConfig& c) {
  const int w = c.width, h = c.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // every pixel centre of the distorted image, back through the lens (OpenCV's iterative inverse)
  cv::Mat pixels(static_cast<int>(n), 1, CV_64FC2);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) pixels.at<cv::Vec2d>(v * w + u) = cv::Vec2d(u + 0.5, v + 0.5);
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec4d D(c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]);
  cv::Mat rays;
  cv::undistortPoints(pixels, rays, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-10));
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Vec2d r = rays.at<cv::Vec2d>(static_cast<int>(i));
    // the inverse must reproduce the pixel: otherwise the lens folds over there
    const Eigen::Vector2d d = distort_normalized(c, Eigen::Vector2d(r[0], r[1]));
    const cv::Vec2d p = pixels.at<cv::Vec2d>(static_cast<int>(i));
    if (!(std::abs(c.cx + c.fx * d.x() - p[0]) < 0.05 && std::abs(c.cy + c.fy * d.y() - p[1]) < 0.05))
      throw std::invalid_argument("camera '" + c.name + "': the lens distortion folds over inside the image");
    x0 = std::min(x0, r[0]), x1 = std::max(x1, r[0]), y0 = std::min(y0, r[1]), y1 = std::max(y1, r[1]);
  }
  LensRemap out;
  CameraConfig& p = out.pinhole;
  p = c;
  p.distortion = {};
  // half a pixel of margin on each side for the bilinear sampling
  const double f = std::min({c.fx, (w - 1.0) / (x1 - x0), (h - 1.0) / (y1 - y0)});
  p.fx = p.fy = f;
  p.cx = 0.5 * w - f * 0.5 * (x0 + x1);
  p.cy = 0.5 * h - f * 0.5 * (y0 + y1);
  out.map_x.resize(n);
  out.map_y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Vec2d r = rays.at<cv::Vec2d>(static_cast<int>(i));
    // cv::remap samples at pixel centres given as integers: subtract the half pixel
    out.map_x[i] = static_cast<float>(p.cx + f * r[0] - 0.5);
    out.map_y[i] = static_cast<float>(p.cy + f * r[1] - 0.5);
  }
  return out;
}

}  // namespace hilsim::render
