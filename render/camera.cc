#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace fathom::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kUpNed(0, 0, -1);  // "up" in the NED world

double Wrap(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// Eye between the surface and the seabed, so the scene is always seen from under water.
Eigen::Vector3d InWater(Eigen::Vector3d eye, double seabed) {
  eye.z() = std::clamp(eye.z(), 0.15, std::max(0.15, seabed - 0.15));
  return eye;
}

// A vehicle at the surface: its bounding sphere reaches above the water.
bool AtSurface(const CameraTarget& target) { return target.position.z() < target.radius; }

// The eye of a chase or orbit camera at `dir` (horizontal unit vector) from the
// vehicle. Under water it is 16 degrees above the vehicle and kept between the
// surface and the seabed; over a surface vehicle it rises into the air, 23
// degrees above it, to see the deck, the surface from above and the waterline
// on the hull (never within 0.1 m of the surface, where the water plane would
// cut the picture in two).
Eigen::Vector3d FollowEye(const Eigen::Vector3d& vehicle, const Eigen::Vector3d& dir, double d, bool at_surface,
                          double seabed) {
  if (!at_surface) return InWater(vehicle + 0.96 * d * dir + 0.28 * d * kUpNed, seabed);
  Eigen::Vector3d eye = vehicle + 0.92 * d * dir + 0.4 * d * kUpNed;
  eye.z() = std::min(eye.z(), -0.1);
  return eye;
}
}  // namespace

bool Camera::Project(const Eigen::Vector3d& p, Eigen::Vector2d* pixel) const {
  const Eigen::Vector4d clip = proj * view * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (clip.w() <= 0) return false;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (ndc.z() < -1 || ndc.z() > 1) return false;
  *pixel = Eigen::Vector2d((ndc.x() + 1) * 0.5 * width, (1 - ndc.y()) * 0.5 * height);
  return true;
}

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d up = up_hint;
  if (f.cross(up).norm() < 1e-6) up = std::fabs(f.x()) < 0.9 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Perspective(double fovy, double aspect, double n, double f) {
  const double c = 1.0 / std::tan(fovy / 2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = c / aspect;
  m(1, 1) = c;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m;
}

Eigen::Matrix4d Orthographic(double l, double r, double b, double t, double n, double f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2 / (r - l);
  m(1, 1) = 2 / (t - b);
  m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 3) = -(t + b) / (t - b);
  m(2, 3) = -(f + n) / (f - n);
  return m;
}

bool ParseCameraType(const std::string& w, CameraType* type) {
  if (w == "chase") *type = CameraType::kChase;
  else if (w == "top") *type = CameraType::kTop;
  else if (w == "orbit") *type = CameraType::kOrbit;
  else if (w == "fixed") *type = CameraType::kFixed;
  else return false;
  return true;
}

const char* CameraTypeName(CameraType type) {
  switch (type) {
    case CameraType::kChase: return "chase";
    case CameraType::kTop: return "top";
    case CameraType::kOrbit: return "orbit";
    case CameraType::kFixed: return "fixed";
  }
  return "?";
}

CameraRig::CameraRig(const CameraSettings& settings, double seabed) : settings_(settings), seabed_(seabed) {}

Camera CameraRig::Update(const CameraTarget& target, double t, int width, int height) {
  Camera cam;
  cam.width = width;
  cam.height = height;
  const double aspect = static_cast<double>(width) / height;
  const double d = settings_.distance > 0 ? settings_.distance : std::max(1.2, 4.2 * target.radius);
  const double near = std::max(0.05, 0.02 * d), far = 400.0;
  switch (settings_.type) {
    case CameraType::kChase: {
      // Behind and above the vehicle; its position and heading pass through a
      // first-order lag (time constant kChaseTau), the camera looks at the vehicle itself.
      if (!started_) {
        smooth_pos_ = target.position;
        smooth_yaw_ = target.yaw;
      } else {
        const double a = 1.0 - std::exp(-std::max(0.0, t - last_t_) / kChaseTau);
        smooth_pos_ += a * (target.position - smooth_pos_);
        smooth_yaw_ = Wrap(smooth_yaw_ + a * Wrap(target.yaw - smooth_yaw_));
      }
      const Eigen::Vector3d back(std::cos(smooth_yaw_), std::sin(smooth_yaw_), 0.0);
      cam.eye = FollowEye(smooth_pos_, -back, d, AtSurface(target), seabed_);
      cam.view = LookAt(cam.eye, target.position, kUpNed);
      cam.proj = Perspective(settings_.fov, aspect, near, far);
      break;
    }
    case CameraType::kOrbit: {
      // Circles the vehicle once every 40 s of simulated time, 16 degrees above it.
      const double a = 2 * kPi * t / 40.0;
      const Eigen::Vector3d around(std::cos(a), std::sin(a), 0.0);
      cam.eye = FollowEye(target.position, around, d, AtSurface(target), seabed_);
      cam.view = LookAt(cam.eye, target.position, kUpNed);
      cam.proj = Perspective(settings_.fov, aspect, near, far);
      break;
    }
    case CameraType::kFixed: {
      cam.eye = settings_.xyz;
      cam.view = LookAt(cam.eye, settings_.look_at, kUpNed);
      cam.proj = Perspective(settings_.fov, aspect, near, far);
      break;
    }
    case CameraType::kTop: {
      // Plan view, north up and east right: the box around everything seen so
      // far (it only grows, so the picture never jitters), with a margin.
      if (!started_) box_min_ = box_max_ = target.position.head<2>();
      box_min_ = box_min_.cwiseMin(target.position.head<2>());
      box_max_ = box_max_.cwiseMax(target.position.head<2>());
      for (const Eigen::Vector3d& p : target.extent_points) {
        box_min_ = box_min_.cwiseMin(p.head<2>());
        box_max_ = box_max_.cwiseMax(p.head<2>());
      }
      const Eigen::Vector2d c = 0.5 * (box_min_ + box_max_);
      const Eigen::Vector2d half = 0.5 * (box_max_ - box_min_);  // north, east
      const double margin = std::max(2.0, 4.0 * target.radius);
      const double h = std::max(half.x(), half.y() / aspect) * 1.08 + margin;  // half the image height, m
      cam.orthographic = true;
      cam.eye = Eigen::Vector3d(c.x(), c.y(), -100.0);
      cam.view = LookAt(cam.eye, Eigen::Vector3d(c.x(), c.y(), 0.0), Eigen::Vector3d(1, 0, 0));
      cam.proj = Orthographic(-h * aspect, h * aspect, -h, h, 1.0, 100.0 + std::max(seabed_, 1.0) + 50.0);
      break;
    }
  }
  started_ = true;
  last_t_ = t;
  return cam;
}

}  // namespace fathom::render
