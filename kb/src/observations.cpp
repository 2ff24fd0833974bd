#include "scenekb/kb/observations.h"

#include <cmath>

namespace scenekb::kb {

namespace {

template <typename Vector>
bool finite(const Vector& v) {
  return v.allFinite();
}

// Empty, or why the quaternion is no orientation.
std::string quaternion_problem(const Eigen::Quaterniond& q, const char* what) {
  if (!finite(q.coeffs())) return std::string(what) + " orientation is not finite";
  const double norm = q.norm();
  if (!std::isfinite(norm)) return std::string(what) + " orientation is too large to normalise";
  if (!(norm > 1e-9)) return std::string(what) + " orientation is a zero quaternion";
  return {};
}

std::string extents_problem(const Eigen::Vector3d& e, const char* what) {
  if (!finite(e)) return std::string(what) + " extents are not finite";
  if (e.minCoeff() < 0) return std::string(what) + " extents cannot be negative";
  return {};
}

std::string problem(const CameraPose& c) {
  if (!finite(c.position)) return "camera position is not finite";
  if (std::string q = quaternion_problem(c.orientation, "camera"); !q.empty()) return q;
  for (const std::optional<double>& fov : {c.horizontal_fov_deg, c.vertical_fov_deg})
    if (fov && !(*fov > 0 && *fov < 180))
      return "camera fields of view must be angles between 0 and 180 degrees";
  return {};
}

std::string problem(const Recognition& r) {
  const std::pair<const char*, const std::string*> words[] = {{"source", &r.source},
                                                              {"type", &r.type},
                                                              {"color", &r.color},
                                                              {"size", &r.size},
                                                              {"shape", &r.shape}};
  for (const auto& [name, word] : words)
    if (word->empty())
      return std::string("recognition ") + name + " must not be empty (`unknown` if not known)";
  if (!finite(r.position)) return "recognition position is not finite";
  if (std::string q = quaternion_problem(r.orientation, "recognition"); !q.empty()) return q;
  if (std::string e = extents_problem(r.extents, "recognition"); !e.empty()) return e;
  if (!(r.similarity >= 0 && r.similarity <= 1))
    return "recognition similarity must be between 0 and 1";
  return {};
}

std::string problem(const Segment& s) {
  if (!finite(s.centroid)) return "segment centroid is not finite";
  if (std::string q = quaternion_problem(s.orientation, "segment"); !q.empty()) return q;
  if (std::string e = extents_problem(s.extents, "segment"); !e.empty()) return e;
  if (s.points < 1 || static_cast<long long>(s.points) > 1'000'000'000'000'000LL)
    return "segment points must be a whole number from 1 to 10^15";
  if (!finite(s.hsv)) return "segment hsv is not finite";
  if (!(s.hsv.x() >= 0 && s.hsv.x() <= 360) || !(s.hsv.y() >= 0 && s.hsv.y() <= 1) ||
      !(s.hsv.z() >= 0 && s.hsv.z() <= 1))
    return "segment hsv must be a hue of 0..360 degrees, a saturation and a value of 0..1";
  return {};
}

std::string problem(const Tick&) { return {}; }

}  // namespace

std::string observation_problem(const Observation& observation) {
  if (!std::isfinite(observation.t)) return "t must be a finite number";
  return std::visit([](const auto& what) { return problem(what); }, observation.what);
}

}  // namespace scenekb::kb
