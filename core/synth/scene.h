// Synthetic scenes with ground truth: a description of a world (base plane Y = 0 with
// boxes, cylinders, ramps, landmark markers, shadow patches) and of the rig that looks
// at it. The renderer (renderer.h) ray-casts fisheye images of it through the camera
// models; heightAt() is the truth every accuracy test compares with.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/io/landmarks.h"
#include "core/io/rig.h"

namespace fslab {

// A box standing on the base plane: footprint centre (x, z), size along its own length
// axis (heading yaw_deg from +Z toward +X) and width axis, and height.
// Footprint: the rectangle of all points c + s * (sin yaw, cos yaw) + w * (cos yaw, -sin yaw)
// in (X, Z) with |s| <= length / 2, |w| <= width / 2, c = (x, z).
struct Box {
  double x = 0, z = 0, width = 0.1, length = 0.1, height = 0.1, yaw_deg = 0;
  std::string label;  // groups primitives into one object in truth.json ("car"); may be ""
};
// A vertical cylinder standing on the base plane.
struct Cylinder {
  double x = 0, z = 0, radius = 0.05, height = 0.1;
  std::string label;
};
// A ramp: a rectangle on the base plane whose top rises linearly from 0 at its start
// to `height` at its end along the length axis (heading yaw_deg), with a vertical end face.
struct Ramp {
  double x = 0, z = 0, width = 0.3, length = 0.5, height = 0.1, yaw_deg = 0;
  std::string label;
};
// A darker patch on the base plane (changes brightness, not geometry): rectangle.
struct Shadow {
  double x = 0, z = 0, width = 0.5, length = 0.5, yaw_deg = 0, factor = 0.6;
};
// A square ArUco marker (DICT_4X4_50) whose centre is a landmark.
struct MarkerBoard {
  std::string landmark_id;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // facing direction
  double size = 0.15;                                  // side, m
  int aruco_id = 0;
};

// The rectangle of the base plane (axis-aligned in X, Z) over which truth.json samples
// heights; the floor scene's is the floor-plane rectification paper's target area.
struct TruthArea {
  double x = 0, z = 0;               // centre
  double width = 2, length = 2;      // extent along X and along Z, m
  double cell = 0.02;                // grid cell, m
};

struct Scene {
  std::string name;
  Rig rig;  // cameras with true poses
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Ramp> ramps;
  std::vector<Shadow> shadows;
  std::vector<MarkerBoard> markers;
  double texture_scale = 0.01;   // m, finest texture feature on surfaces
  unsigned seed = 1;             // texture and noise
  double gain_left = 1.0, gain_right = 1.0;  // brightness of each camera
  double noise_sigma = 0.0;      // grey levels
  bool rig_in_view = false;      // a part of the rig (tripod leg) appears; masks made
  int supersample = 2;           // anti-aliasing: samples per pixel per axis
  TruthArea truth_area;          // where truth.json's height grid is sampled

  // True height (Y of the top surface) at base-plane point (x, z); 0 on the bare floor.
  double heightAt(double x, double z) const;
  Landmarks landmarks() const;
  // Throws InputError naming the field ("boxes[2].height: must be > 0", ...).
  void validate() const;
};

// Parts of the rig that stand in the scene when rig_in_view is set: the tripod's centre
// column, a vertical cylinder behind and below the cameras (world frame, derived from the
// cameras' poses). Not part of heightAt() or truth.json's objects; rendered dark and masked.
std::vector<Cylinder> rigParts(const Scene& scene);

// Built-in scenes: "floor" (the floor-plane rectification paper's setup), "road" (Yamaguchi's setup), and
// "road-background" (the road without objects). Throws InputError for other names.
Scene builtinScene(const std::string& name);
std::vector<std::string> builtinSceneNames();

// Scene files (documented in docs/synthetic-scenes.md).
Scene sceneFromJson(const nlohmann::json& j);
nlohmann::json sceneToJson(const Scene& scene);

}  // namespace fslab
