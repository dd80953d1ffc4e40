#pragma once
// Lens distortion for a rendered camera: the renderer draws an ideal pinhole
// image, wide enough to hold every ray the real lens sees, and a remap turns
// it into the image the distorted lens makes (render/camera_model.h has the
// model). Barrel distortion (k1 < 0) sees past the pinhole's corners, so the
// pinhole image is drawn with a shorter focal length; pincushion keeps the
// camera's own.
//
// Thread safety: plain values; make_lens_remap is a pure function.

#include <vector>

#include "render/camera_model.h"

namespace hilsim::render {

struct LensRemap {
  CameraConfig pinhole;  // the camera to render: same size, fx = fy = f', its own cx, cy
  // per pixel of the distorted image (row-major, width x height): where to
  // sample the pinhole image, in its pixels
  std::vector<float> map_x, map_y;
};

// throws std::invalid_argument when the lens folds over inside the image
LensRemap make_lens_remap(const CameraConfig& c);

}  // namespace hilsim::render
