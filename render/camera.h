// Camera models in the render world, which is the marine NED world frame
// itself (x north, y east, z down; right-handed, so OpenGL's right-handed eye
// space works unchanged). Pure math (Eigen only): the scene uses view/proj,
// the tests use Project() to check where a world point lands in the image.
//
// Eye space is OpenGL's: x right, y up, looking along -z. Pixels are counted
// from the image's top-left corner, x right, y down; pixel (i, j) covers
// [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5).
#ifndef FATHOM_RENDER_CAMERA_H_
#define FATHOM_RENDER_CAMERA_H_

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace fathom::render {

struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();  // world NED -> eye
  Eigen::Matrix4d proj = Eigen::Matrix4d::Identity();  // eye -> clip
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();       // NED, m (orthographic: far above the scene)
  bool orthographic = false;
  int width = 1, height = 1;  // px

  // Pixel position of a world point; false if it is behind the camera or
  // outside the near/far range (it may still be outside the image).
  bool Project(const Eigen::Vector3d& p_ned, Eigen::Vector2d* pixel) const;
};

// Right-handed look-at: eye space -z points from eye to target, +y along `up`.
Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);
// OpenGL's perspective (vertical field of view in radians) and orthographic projections.
Eigen::Matrix4d Perspective(double fovy, double aspect, double near, double far);
Eigen::Matrix4d Orthographic(double left, double right, double bottom, double top, double near, double far);

enum class CameraType { kChase, kTop, kOrbit, kFixed };
// "chase" | "top" | "orbit" | "fixed"; false if the word is none of them.
bool ParseCameraType(const std::string& word, CameraType* type);
const char* CameraTypeName(CameraType type);

struct CameraSettings {
  std::string name = "chase";  // also the frame folder's name when a run has several cameras
  CameraType type = CameraType::kChase;
  int vehicle = 0;             // index of the vehicle followed (chase, orbit; top centres on it without a path)
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();      // fixed: eye, NED m
  Eigen::Vector3d look_at = Eigen::Vector3d::Zero();  // fixed: target, NED m
  double fov = 60.0 * 3.14159265358979323846 / 180.0;  // vertical field of view, rad (perspective cameras)
  double distance = 0.0;       // chase, orbit: eye-to-vehicle distance, m; 0 = from the vehicle's size:
                               // 4.2 x its bounding radius (>= 1.2 m), so it fills about 40 % of the height
};

// What a camera follows at one frame.
struct CameraTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // followed vehicle's origin, NED
  double yaw = 0.0;                                    // its heading, rad
  double radius = 0.5;                                 // its bounding radius, m
  // Top view: everything the plan view should keep in the picture (path, trail, vehicles), NED.
  std::vector<Eigen::Vector3d> extent_points;
};

// One camera of a run, with the state it smooths over frames (chase) or
// accumulates (top view extent). Frames must come in increasing time.
class CameraRig {
 public:
  // seabed: depth of the seabed (m, NED z). Chase and orbit eyes stay between
  // the surface and the seabed, 16 degrees above the vehicle, while it is
  // submerged; over a vehicle at the surface (its bounding sphere reaches above
  // the water: z < radius) they rise into the air, 23 degrees above it, at
  // least 0.1 m over the surface, to show its deck and waterline.
  CameraRig(const CameraSettings& settings, double seabed);
  Camera Update(const CameraTarget& target, double t, int width, int height);
  const CameraSettings& settings() const { return settings_; }

  // Chase smoothing time constant, s (first-order lag on simulated time).
  static constexpr double kChaseTau = 0.6;

 private:
  CameraSettings settings_;
  double seabed_;
  bool started_ = false;
  double last_t_ = 0.0;
  Eigen::Vector3d smooth_pos_ = Eigen::Vector3d::Zero();
  double smooth_yaw_ = 0.0;
  Eigen::Vector2d box_min_, box_max_;  // top view: the extent seen so far (north, east)
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_CAMERA_H_
