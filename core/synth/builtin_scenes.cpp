// The built-in scenes (docs/synthetic-scenes.md lists every object):
//   floor            the floor-plane rectification paper, section V.A: a forward-looking 214-degree fisheye pair at
//                    about 1.2 m, Table 1 pose 1 positions, objects of 5..15 cm in the
//                    target area (centre (-0.4, 0, -1.0), 1.6 m x 2.0 m), ArUco landmarks
//                    around the room, the tripod in view.
//   road             Yamaguchi's chapter, section 5.1: a 170-degree equidistant pair with a 0.5 m
//                    baseline, 4 m above the road, looking straight down, with a car,
//                    a motorcycle, pedestrians, a bicycle and shadow patches.
//   road-background  the same rig and road without objects and shadows.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/synth/scene.h"
#include "core/synth/walk.h"
#include "core/util/error.h"

namespace fslab {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

RigCamera equidistantCamera(const std::string& name, int size, double fov_deg,
                            const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  RigCamera cam;
  cam.name = name;
  cam.width = cam.height = size;
  cam.model.type = ModelType::kEquidistant;
  // The image circle of the full field of view touches the image's edges.
  const double radius = (size - 1) / 2.0;
  cam.model.fx = cam.model.fy = radius / deg(fov_deg / 2);
  cam.model.cx = cam.model.cy = radius;
  cam.model.max_fov_deg = fov_deg;
  // Exact zeros instead of 1e-17 round-off, so files show the rotation plainly.
  Eigen::Vector4d q = orientation.coeffs();
  for (int i = 0; i < 4; ++i) q[i] = std::abs(q[i]) < 1e-12 ? 0.0 : q[i];
  cam.pose = Pose{position, Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized()};
  return cam;
}

// A marker board facing the rig horizontally.
MarkerBoard marker(int index, const Eigen::Vector3d& center, const Eigen::Vector3d& look_at,
                   double size) {
  MarkerBoard m;
  m.landmark_id = std::string("L").append(std::to_string(index + 1));
  m.aruco_id = index;
  m.center = center;
  Eigen::Vector3d n = look_at - center;
  n.y() = 0;
  m.normal = n.normalized();
  m.size = size;
  return m;
}

Scene floorScene() {
  Scene s;
  s.name = "floor";
  // Looking along +Z with image right = world -X and image down = world -Y (180 degrees
  // about Z), then pitched 12 degrees down so the floor in front fills the lower image.
  const Eigen::Quaterniond orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(deg(12.0), Eigen::Vector3d::UnitX())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  // The floor-plane rectification paper, Table 1, pose 1 (positions only; the paper's quaternions use its own frame).
  s.rig.cameras.push_back(
      equidistantCamera("left", 1536, 214.0, {-0.243, 1.205, -1.839}, orientation.normalized()));
  s.rig.cameras.push_back(
      equidistantCamera("right", 1536, 214.0, {-0.396, 1.213, -1.832}, orientation.normalized()));

  // Objects in the target area X in [-1.2, 0.4], Z in [-2.0, 0.0], >= 15 cm apart.
  s.boxes = {
      {-0.90, -1.40, 0.30, 0.25, 0.15, 0.0, "box-a"},
      {0.15, -1.35, 0.25, 0.35, 0.08, 30.0, "box-b-yawed"},
      {-0.35, -0.70, 0.40, 0.30, 0.05, 0.0, "step"},
  };
  s.cylinders = {{-0.90, -0.70, 0.12, 0.12, "cylinder"}};
  s.ramps = {{-0.40, -1.35, 0.35, 0.50, 0.10, 0.0, "ramp"}};

  // Landmarks around the room at 0.5..1.5 m, facing the rig.
  const Eigen::Vector3d rig_center(-0.32, 1.2, -1.84);
  const std::vector<Eigen::Vector3d> centers = {
      {-1.90, 0.70, 0.90}, {-1.10, 1.20, 0.90}, {-0.35, 0.55, 0.90}, {0.40, 1.20, 0.90},
      {1.20, 0.70, 0.90},  {-0.75, 1.50, 0.90}, {-2.30, 1.00, -0.20}, {-2.30, 0.60, -1.10},
      {1.50, 1.00, -0.20}, {1.50, 0.60, -1.10}, {-1.50, 0.50, 0.30},  {0.90, 0.50, 0.30},
  };
  for (std::size_t i = 0; i < centers.size(); ++i) {
    s.markers.push_back(marker(static_cast<int>(i), centers[i], rig_center, 0.25));
  }
  // Features 10..160 mm. Finer texture aliases in the far part of the target area, where
  // one fisheye pixel covers ~1 cm of floor, and the two cameras then see different
  // patterns (real lenses and pixels low-pass the scene; 2x2 supersampling does not).
  s.texture_scale = 0.010;
  s.seed = 1;
  s.noise_sigma = 1.0;
  s.rig_in_view = true;  // the floor-plane rectification paper, section V.A: "the tripod ... appear[s] in the captured images"
  s.truth_area = {-0.4, -1.0, 1.6, 2.0, 0.02};
  return s;
}

Scene roadScene(bool with_objects) {
  Scene s;
  s.name = with_objects ? "road" : "road-background";
  // Optical axis = world -Y (down); image right = world +X (the baseline), image down =
  // world +Z (along the road): 90 degrees about X.
  const Eigen::Quaterniond orientation(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
  s.rig.cameras.push_back(equidistantCamera("left", 960, 170.0, {-0.25, 4.0, 0.0}, orientation));
  s.rig.cameras.push_back(equidistantCamera("right", 960, 170.0, {0.25, 4.0, 0.0}, orientation));
  if (with_objects) {
    // Yamaguchi's chapter, section 5.2: a car (120 cm) and a motorcycle with rider (140 cm) abreast
    // about 1 m apart; pedestrians (170, 167, 161 cm) and a bicycle.
    s.boxes = {
        {-2.20, 1.00, 1.70, 4.20, 0.75, 0.0, "car"},
        {-2.20, 0.80, 1.50, 2.20, 1.20, 0.0, "car"},
        {0.00, 1.50, 0.70, 2.00, 1.40, 0.0, "motorcycle"},
        {1.80, -2.20, 0.50, 1.70, 1.10, 20.0, "bicycle"},
    };
    s.cylinders = {
        {2.20, 1.20, 0.25, 1.70, "pedestrian-1"},
        {3.30, 2.60, 0.25, 1.67, "pedestrian-2"},
        {-0.80, -3.00, 0.25, 1.61, "pedestrian-3"},
    };
    s.shadows = {
        {-1.05, 1.00, 0.60, 4.20, 0.0, 0.55},
        {2.20, 1.90, 0.40, 1.00, 0.0, 0.60},
        {3.00, -4.00, 3.00, 2.50, 15.0, 0.50},
    };
  }
  s.texture_scale = 0.02;  // features 2..32 cm; ~1.2 cm per pixel below the rig
  s.seed = 7;
  s.noise_sigma = 1.0;
  s.truth_area = {0.0, 0.0, 12.0, 12.0, 0.05};
  return s;
}

}  // namespace

// The walk's world (walk.h): a textured floor, a 4 cm step 0.6 m deep across the corridor
// at Z 1.6..2.2 and a ramp rising 0..5 cm over Z 2.5..3.1; the rig at rest at the origin.
Scene walkScene(const WalkOptions& options) {
  options.check();
  Scene s;
  s.name = "walk";
  const Eigen::Quaterniond orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(deg(35.0), Eigen::Vector3d::UnitX())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  s.rig.cameras.push_back(equidistantCamera("left", options.image_size, 200.0, {0.06, 0.6, 0.0}, orientation));
  s.rig.cameras.push_back(equidistantCamera("right", options.image_size, 200.0, {-0.06, 0.6, 0.0}, orientation));
  s.boxes = {{0.0, 1.9, 2.0, 0.6, 0.04, 0.0, "step"}};
  s.ramps = {{0.0, 2.8, 2.0, 0.6, 0.05, 0.0, "ramp"}};
  s.texture_scale = 0.01;
  s.seed = 3;
  s.noise_sigma = 1.0;
  s.truth_area = {0.0, 2.0, 1.2, 4.0, 0.02};
  return s;
}

std::vector<std::string> builtinSceneNames() { return {"floor", "road", "road-background"}; }

Scene builtinScene(const std::string& name) {
  if (name == "floor") return floorScene();
  if (name == "road") return roadScene(true);
  if (name == "road-background") return roadScene(false);
  throw InputError("unknown scene '" + name + "' (built-in scenes: floor, road, road-background)");
}

}  // namespace fslab
