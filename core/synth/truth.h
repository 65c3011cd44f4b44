// Ground truth of a synthetic scene as outside tools read it: truth.json
// ("fslab.synth-truth.v1", docs/synthetic-scenes.md) — the true poses, the objects, one
// summary per object in the terms of the objects CSV (spec, "Object output"), and a height
// grid over the scene's truth area.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/synth/scene.h"

namespace fslab {

// One object as the objects pipeline should find it: the primitives sharing a label (or
// one unlabelled primitive, named "box[2]", "cylinder[0]", ...). Footprint moments follow
// the spec's object output: centroid (x, z); the ellipse with the footprint's second
// moments, semi-axis = 2 sqrt(eigenvalue); major/minor are full axis lengths; angle_deg
// is the major axis's heading from +Z toward +X in (-90, 90]; height the greatest top.
struct ObjectTruth {
  std::string label;
  double x = 0, z = 0, angle_deg = 0, major = 0, minor = 0, height = 0;
  double area = 0;    // footprint area, m^2
  double volume = 0;  // m^3: the scene's height integrated over the footprint
};

// Footprint moments are sampled on a grid fine enough for ~0.1% accuracy.
std::vector<ObjectTruth> objectTruths(const Scene& scene);

nlohmann::json truthToJson(const Scene& scene);

}  // namespace fslab
