// A sweep: one scene run at every combination of some keys' values, e.g. the
// paper's curve h against d_t/d. The sweep file (TOML) names the scene, the
// overrides shared by every case ([set]) and the values to combine ([vary],
// in the order written: the last key varies fastest):
//
//   scene = "../incline3d/thin.toml"        # relative to the sweep file
//   [set]
//   "run.duration" = 30.0
//   [vary]
//   "scene.size_ratio" = [1, 2, 4, 8]
//   "tracers.release" = ["surface", "bottom"]
//
// Each case is the scene with `--set` overrides, and a folder name made of
// the varied keys' last parts and values ("size_ratio-8_release-bottom").
//
// Where a figure needs different settings for part of its points (the 2D
// incline is 160 d long up to d_t/d = 6 and 300 d beyond), [[group]] tables
// each add their own [set] and [vary] to the shared ones; the cases are those
// of every group in order:
//
//   [[group]]
//   [group.vary]
//   "scene.size_ratio" = [1.5, 2, 4, 6]
//   [[group]]
//   [group.set]
//   "incline.length" = 300
//   [group.vary]
//   "scene.size_ratio" = [8, 10, 12]
#pragma once

#include <string>
#include <vector>

namespace granseg {

struct SweepCase {
  std::string name;                 // folder name within the sweep's results
  std::vector<std::string> sets;    // "key=value", the shared ones first
};

struct Sweep {
  std::string file;
  std::string scene;  // path of the scene file, resolved against the sweep file's folder
  std::vector<SweepCase> cases;
};

// Reads and expands a sweep file. Throws InputError naming the file and the
// key on a syntax error, a missing scene, an unknown table, a [vary] entry
// that is not a non-empty array of numbers, strings or booleans, or a key
// both set and varied (or set in a group and outside it), an unknown key in
// a group, or two cases with the same folder name. Keys are checked against
// the scene schema by `granseg sweep`, which loads each case's scene before
// it runs any.
Sweep load_sweep(const std::string& path);

}  // namespace granseg
