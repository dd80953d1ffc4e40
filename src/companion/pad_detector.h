#pragma once
// Finds the case study's landing pad — concentric black and white rings,
// edges at 0.2, 0.4, 0.6, 0.8 and 1.0 of its radius (worlds/landing.xml) —
// in a camera image, with OpenCV: grey, Otsu threshold, contours with their
// hierarchy, an ellipse fitted to each closed contour, then groups of
// ellipses that share a centre and whose sizes follow the rings' ratios,
// checked by the colours between them (black centre, white, black, ...).
// Perspective turns the rings into ellipses with (nearly) one centre, so
// tilt and gimbal angles are fine; the centre is the mean of the matched
// ellipses' centres (sub-pixel).
//
// Result: the centre in pixels, the outer ring's semi-axes, how many of the
// five ring edges matched, and a confidence in [0, 1] (matched edges and how
// well their radii fit the pattern). A lone black disc or a white mat has
// one or two edges: below `min_edges` it is not a pad.
//
// Close to the pad the outer rings leave the image (at 1 m only the 0.2 and
// 0.4 edges are whole). A tracker that knows about how large the pad should
// look (expected_radius_px, from its last fix and the height it has
// descended since) may pass it: then fewer edges are enough (down to the
// centre disc alone), the scale is taken from the hint where ring ratios
// are ambiguous, and the confidence counts the edges that fit in the image.
//
// Thread safety: a detector per thread (it keeps scratch images).

#include <cstdint>
#include <vector>

namespace hilsim::companion {

struct PadDetection {
  bool found = false;
  double u = 0, v = 0;  // centre, pixels (origin at the top-left pixel's corner)
  double outer_a_px = 0, outer_b_px = 0;  // semi-axes of the largest matched edge, scaled to the pad's rim
  int edges = 0;  // ring edges matched (of 5)
  double confidence = 0;
};

struct PadDetectorConfig {
  int min_edges = 3;
  int min_edges_tracking = 1;  // with an expected size
  double expected_tolerance = 0.35;  // relative error allowed on the rim radius against the expectation
  double centre_tolerance_px = 3.0;  // ellipses of one pad share a centre within this (plus 2 % of their size)
  double ratio_tolerance = 0.12;  // relative error allowed on each ring's size ratio
  int min_contour_points = 12;
  double min_band_agreement = 0.85;  // of the samples between the edges that have the pad's colour
};

class PadDetector {
 public:
  explicit PadDetector(const PadDetectorConfig& config = {});
  ~PadDetector();
  PadDetector(const PadDetector&) = delete;
  PadDetector& operator=(const PadDetector&) = delete;
  // an RGB8 image, top row first, `stride` bytes per row
  // expected_radius_px > 0: how large the rim should look (a tracker's prediction)
  PadDetection detect(const std::uint8_t* rgb, int width, int height, int stride, double expected_radius_px = 0);

 private:
  PadDetection detect_in_binary(int width, int height, double expected_radius_px);
  struct Impl;
  Impl* impl_;
  PadDetectorConfig config_;
};

}  // namespace hilsim::companion
