#pragma once
// The web view's data, as JSON: the scene (world geometry, vehicles' shapes,
// lighting), sent once per page load, and the state (vehicles, objects,
// status texts, timing), pushed at up to 30 Hz. docs/web.md documents both.
//
// Frames: everything the page gets is in the world file's ENU frame (x east,
// y north, z up) with body frames FLU (x forward, y left, z up), so three.js
// draws it with z up and no conversion; the simulation's NED/FRD values are
// converted here. Units: metres, seconds, degrees only where a name says so.
//
// Thread safety: ViewModel is the web thread's own. It reads the core's
// sessions through their published snapshots (SeqLocks), the router's
// telemetry board (it is the board's one reader) and the world's object poses;
// it never blocks a sim, router or world thread.

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core.h"
#include "world/scene_description.h"

namespace hilsim::web {

struct TextRecord {
  std::uint64_t seq = 0;  // 1, 2, ... in the order heard
  std::uint8_t sysid = 0;
  std::uint8_t severity = 0;
  double wall_s = 0;  // since the run started
  std::string text;
};

class ViewModel {
 public:
  explicit ViewModel(runtime::FrameworkCore& core);

  // the scene (JSON); textures are served separately (texture_png)
  const std::string& scene_json() const { return scene_json_; }
  // texture `i` of the scene as PNG (empty when there is none)
  std::string texture_png(std::size_t i) const;
  std::size_t texture_count() const { return scene_.textures.size(); }

  // the state now (JSON), with the newest STATUSTEXTs (numbered)
  std::string state_json();

 private:
  runtime::FrameworkCore& core_;
  world::SceneDescription scene_;
  std::string scene_json_;
  std::vector<TextRecord> texts_;  // the last 200
  std::uint64_t text_count_ = 0;
  // for the real-time factor per vehicle
  std::vector<std::uint64_t> last_sim_us_;
  std::vector<double> last_wall_s_, rtf_;
};

}  // namespace hilsim::web
