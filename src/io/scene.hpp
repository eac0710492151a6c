// Scene files: several flowers and obstacles (include/anthesis/scene.hpp), as JSON with
// the same strictness as presets (preset.hpp): a wrong type, a missing field, a value out
// of range, a non-finite number or an unknown key is an error naming the file, the key and
// what was expected, and nothing is applied unless the whole scene is valid.
//
// {
//   "version": 1,
//   "description": "…",
//   "animation": { "frames": 240, "interval": 0.05,     // the scene's timeline, for all
//                  "history": 0 },                       // optional: the most frames kept,
//                                                        // 0 (all) or 2..100000
//   "collision": { "enabled": true },                    // detection/avoidance for all
//   "threads": 0,                                        // 0: every core
//   "ground": { "enabled": true, "height": -1.0 },       // optional
//   "flowers": [                                         // optional if "garden" is given
//     { "preset": "default" | "PATH.json" | { a whole preset object },
//       "set": ["petals.count=8", …],                    // optional overrides of that preset
//       "position": [x, y, z], "yaw": 0, "scale": 1, "delay": 0, "seed": 3 }  // all optional
//   ],
//   "garden": {                                          // optional: generated flowers,
//     "layout": "grid" | "random" | "phyllotaxis",       // appended after "flowers"
//     "count": 9, "spacing": 7, "width": 30, "depth": 30, "scale": [1, 1], "delay": 0,
//     "dome": 0, "turn": true, "seed": 1, "preset": "default", "set": [] },
//   "obstacles": [ { "shape": "sphere", "centre": [x, y, z], "radius": 1 },
//                  { "shape": "box", "centre": [x, y, z], "size": [w, d, h], "yaw": 0 } ]
// }
//
// A preset path is relative to the scene file's folder; "default" is the built-in
// default preset. A flower whose "preset" is an object may also carry "source": "NAME",
// what those parameters came from (SceneFlower::preset; scene_to_json writes it, so a
// saved scene loads back identical).
#pragma once

#include "anthesis/scene.hpp"
#include "io/preset.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace anthesis::io {

inline constexpr int kSceneVersion = 1;

// Validates and converts a scene document; `source` names it in messages and `folder` is
// where relative preset paths start. Throws PresetError.
SceneParams scene_from_json(const nlohmann::json& doc, const std::string& source,
                            const std::string& folder);

// Every flower written out whole (its parameters inline, the garden expanded), so the
// file stands alone and loads back to the same scene.
nlohmann::json scene_to_json(const SceneParams& scene);

// Reads, applies "--set key.path=value" overrides to the scene document (as for presets:
// the key must exist), and validates. Throws PresetError.
SceneParams load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// load_scene on text already read: `source` names it in messages (a path) and `folder` is
// where relative preset paths start. Throws PresetError.
SceneParams parse_scene(const std::string& text, const std::string& source,
                        const std::string& folder, const std::vector<std::string>& overrides = {});

// Writes the scene atomically (a failed save leaves the old file as it was); throws
// IoError naming the file and the reason.
void save_scene(const std::string& path, const SceneParams& scene);

// The state file of a scene frame:
// { "frame", "time",
//   "flowers": [ { "placement": { "position": [..], "yaw": .., "scale": .., "delay": .. },
//                  "state": { one flower's state, as state_text, in its own frame } } ],
//   "contacts": [ [flower, petal, other_flower, other], … ] }   (other_flower −1: an
//   obstacle, or the ground when other is −1)
// `sim` gives the placements and each flower's parameters and growth functions (its
// masses and forces); `frame` is one of its frames.
std::string scene_state_text(const SceneSimulation& sim, const SceneFrame& frame);

}  // namespace anthesis::io
