// Identity in rules/tabletop.yaml against a reference, over generated episodes: blocks of a
// few types, colours and sizes (some alike) placed, removed and put back, seen by plain
// LINE-MOD (colour unknown), by LINE-MOD&HS, sometimes without a size, and by segments, the
// observations of a frame in a random order. After every observation the KB's objects (ids,
// attributes, confidence, position, orientation, extents, last seen, in the scene or
// remembered) must be the reference's.
//
// The reference is docs/world-model.md's identity and confidence rules written as plain
// loops: the nearest in-scene match within the radius, else the remembered one last seen
// nearest, else the unknown object there, else a new object; `unknown` contradicts and
// matches anything; an unknown object where a known one is recognised gives way; segments
// keep the objects whose boxes they share most of a footprint and some height with, and make
// unknown objects of what they explain nothing of. Scenes
// are kept flat (nothing stacked), so no object is ever occluded; the test checks that.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "scenekb/kb/geometry.h"
#include "scenekb/kb/world_model.h"

namespace scenekb::kb {
namespace {

// rules/tabletop.yaml's parameters.
constexpr double kMinSimilarity = 0.95;
constexpr double kMatchRadius = 0.04;
constexpr double kReach = 0.2;
constexpr double kInitialConfidence = 50, kGain = 10, kDecay = 10;
constexpr double kUnseenGrace = 0.5;
constexpr long kMinSegmentPoints = 200;
constexpr double kSegmentOverlap = 0.5, kContactTolerance = 0.01;
constexpr double kViewMarginDeg = 5, kViewNear = 0.3, kViewFar = 2;

const std::string kUnknown = "unknown";

struct Camera {
  Eigen::Vector3d position{0, -0.6, 0.5};
  Eigen::Quaterniond orientation;
  double hfov = 60, vfov = 46;
  Camera() {
    const Eigen::Vector3d z = (Eigen::Vector3d::Zero() - position).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = z.cross(x);
    r.col(2) = z;
    orientation = Eigen::Quaterniond(r);
  }
  [[nodiscard]] bool sees(const Eigen::Vector3d& p) const {
    FieldOfView v;
    v.position = position;
    v.orientation = orientation;
    v.horizontal_deg = hfov;
    v.vertical_deg = vfov;
    v.margin_deg = kViewMarginDeg;
    v.near = kViewNear;
    v.far = kViewFar;
    return in_view(v, p);
  }
};

// What the reference believes about one object.
struct Believed {
  std::string type, color, size;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  double confidence = 0;
  double last_seen = 0;
  bool in_scene = true;
};

double distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = a - b;
  return std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());  // as the rules' hypot
}

bool compatible(const std::string& known, const std::string& seen) {
  return known == seen || known == kUnknown || seen == kUnknown;
}

class Reference {
 public:
  explicit Reference(Camera camera) : camera_(std::move(camera)) {}

  void observe(const Observation& o) {
    if (const auto* r = std::get_if<Recognition>(&o.what)) {
      recognise(*r, o.t);
    } else if (const auto* s = std::get_if<Segment>(&o.what)) {
      segment(*s, o.t);
    } else if (std::holds_alternative<Tick>(o.what)) {
      tick(o.t);
    }
  }
  [[nodiscard]] const std::map<std::string, Believed>& objects() const { return objects_; }

 private:
  [[nodiscard]] bool expected(const Believed& b) const {
    return b.in_scene && camera_.sees(b.position);
  }

  // The id among `objects_` that `ok` accepts at the least distance from `p`, ties to the
  // least id (the map's order).
  template <typename Ok>
  std::optional<std::string> nearest(const Eigen::Vector3d& p, Ok ok) const {
    std::optional<std::string> best;
    double best_d = 0;
    for (const auto& [id, b] : objects_) {
      if (!ok(b)) continue;
      const double d = distance(p, b.position);
      if (!best || d < best_d) {
        best = id;
        best_d = d;
      }
    }
    return best;
  }

  [[nodiscard]] bool within_radius(const Believed& b, const Eigen::Vector3d& p) const {
    return std::abs(p.x() - b.position.x()) < kMatchRadius &&
           std::abs(p.y() - b.position.y()) < kMatchRadius &&
           distance(p, b.position) < kMatchRadius;
  }

  void recognise(const Recognition& r, double t) {
    if (!(r.similarity >= kMinSimilarity)) return;
    const Eigen::Vector3d& p = r.position;
    const auto in_scene = nearest(p, [&](const Believed& b) {
      return b.in_scene && b.type == r.type && compatible(b.color, r.color) &&
             compatible(b.size, r.size) && within_radius(b, p);
    });
    const auto remembered = nearest(p, [&](const Believed& b) {
      return !b.in_scene && b.type == r.type && compatible(b.color, r.color) &&
             compatible(b.size, r.size);
    });
    const auto unknown_here = nearest(p, [&](const Believed& b) {
      return b.in_scene && b.type == kUnknown && within_radius(b, p);
    });
    const std::optional<std::string> known_here = in_scene ? in_scene : remembered;
    // Every update sees the KB as it was before the event: decide first, then act.
    const auto place = [&](Believed& b) {
      b.position = r.position;
      b.orientation = r.orientation;
      b.extents = r.extents;
      b.last_seen = t;
    };
    if (in_scene) {
      Believed& b = objects_.at(*in_scene);
      const bool name_color = b.color == kUnknown && r.color != kUnknown;
      const bool name_size = b.size == kUnknown && r.size != kUnknown;
      b.type = r.type;
      place(b);
      b.confidence = std::clamp(b.confidence + kGain, 0.0, 100.0);
      if (name_color) b.color = r.color;
      if (name_size) b.size = r.size;
    } else if (remembered) {
      Believed& b = objects_.at(*remembered);
      b.in_scene = true;
      place(b);
      b.confidence = kInitialConfidence;
    } else if (unknown_here) {
      Believed& b = objects_.at(*unknown_here);
      b.type = r.type;
      b.color = r.color;
      b.size = r.size;
      place(b);
      b.confidence = std::clamp(b.confidence + kGain, 0.0, 100.0);
    } else {
      Believed b{r.type, r.color, r.size};
      place(b);
      b.confidence = kInitialConfidence;
      objects_[fresh()] = b;
    }
    if (known_here && unknown_here) objects_.erase(*unknown_here);
  }

  void segment(const Segment& s, double t) {
    const OrientedBox box{s.centroid, s.orientation, s.extents};
    bool explains = false;
    for (auto& [id, b] : objects_) {
      if (!b.in_scene || std::abs(b.position.x() - s.centroid.x()) >= kReach ||
          std::abs(b.position.y() - s.centroid.y()) >= kReach)
        continue;
      // Most of the smaller footprint shared with the object's grown by the contact tolerance,
      // and more than the contact tolerance of height (or half the thinner box's).
      const OrientedBox object{b.position, b.orientation, b.extents};
      const OrientedBox grown{
          b.position, b.orientation,
          b.extents + Eigen::Vector3d(2 * kContactTolerance, 2 * kContactTolerance, 0)};
      const double shared_height =
          std::min(top_z(box), top_z(object)) - std::max(bottom_z(box), bottom_z(object));
      const double enough =
          std::min(kContactTolerance, 0.5 * std::min(s.extents.z(), b.extents.z()));
      if (!(footprint_overlap(box, grown) > kSegmentOverlap && shared_height > enough)) continue;
      b.last_seen = t;
      explains = true;
    }
    if (explains || s.points < kMinSegmentPoints || !camera_.sees(s.centroid)) return;
    Believed b{kUnknown, kUnknown, kUnknown, s.centroid, s.orientation, s.extents};
    b.confidence = kInitialConfidence;
    b.last_seen = t;
    objects_[fresh()] = b;
  }

  void tick(double t) {
    std::vector<std::string> forgotten;
    for (auto& [id, b] : objects_) {
      if (!expected(b) || !(t - b.last_seen > kUnseenGrace)) continue;
      if (b.confidence > kDecay) {
        b.confidence -= kDecay;
      } else if (b.type != kUnknown) {
        b.confidence = 0;
        b.in_scene = false;
      } else {
        forgotten.push_back(id);
      }
    }
    for (const std::string& id : forgotten) objects_.erase(id);
  }

  std::string fresh() { return "obj" + std::to_string(++issued_); }

  Camera camera_;
  std::map<std::string, Believed> objects_;
  int issued_ = 0;
};

// A block of the scene: what it is and, while it is on the table, where.
struct Block {
  std::string type, color, size;
  Eigen::Vector3d extents;
  std::optional<Eigen::Vector3d> at;  // its centre, when on the table
  std::optional<Eigen::Vector3d> last_at;
  double yaw = 0;
};

Block make_block(std::mt19937_64& rng) {
  const char* types[] = {"cube", "cylinder"};
  const char* colors[] = {"red", "green", "blue"};
  const char* sizes[] = {"small", "large"};
  Block b;
  b.type = types[rng() % 2];
  b.color = colors[rng() % 3];
  b.size = sizes[rng() % 2];
  const double edge = b.size == "small" ? 0.05 : 0.08;
  b.extents = {edge, edge, b.type == "cube" ? edge : edge + 0.01};
  return b;
}

class Episode {
 public:
  explicit Episode(std::uint64_t seed) : rng_(seed) {
    const int n = 3 + static_cast<int>(rng_() % 4);
    for (int i = 0; i < n; ++i) blocks_.push_back(make_block(rng_));
  }

  // The next action and the frames after it, as observations.
  std::vector<Observation> step() {
    act();
    std::vector<Observation> out;
    const int frames = 2 + static_cast<int>(rng_() % 10);
    for (int f = 0; f < frames; ++f) frame(out);
    return out;
  }
  [[nodiscard]] const Camera& camera() const { return camera_; }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0, 1) < p; }

  bool free_at(const Eigen::Vector3d& p) const {
    return std::all_of(blocks_.begin(), blocks_.end(), [&](const Block& b) {
      return !b.at || (b.at->head<2>() - p.head<2>()).norm() > 0.11;
    });
  }

  void act() {
    std::vector<Block*> on, off;
    for (Block& b : blocks_) (b.at ? on : off).push_back(&b);
    const double r = uniform(0, 1);
    if (!off.empty() && r < 0.5) {
      Block& b = *off[rng_() % off.size()];
      // Put back where it was (within 2 cm) if it was here before and that place is free.
      for (int attempt = 0; attempt < 20; ++attempt) {
        Eigen::Vector3d p =
            b.last_at && attempt < 5
                ? Eigen::Vector3d(*b.last_at +
                                  Eigen::Vector3d(uniform(-0.02, 0.02), uniform(-0.02, 0.02), 0))
                : Eigen::Vector3d(uniform(-0.25, 0.25), uniform(-0.2, 0.2), 0);
        p.z() = b.extents.z() / 2;
        if (!free_at(p)) continue;
        b.at = p;
        b.yaw = uniform(0, M_PI / 2);
        break;
      }
    } else if (!on.empty() && r < 0.85) {
      Block& b = *on[rng_() % on.size()];
      b.last_at = b.at;
      b.at.reset();
    }
  }

  void frame(std::vector<Observation>& out) {
    t_ += 0.1;
    const double t = std::round(t_ * 10) / 10;
    CameraPose c;
    c.position = camera_.position;
    c.orientation = camera_.orientation;
    c.horizontal_fov_deg = camera_.hfov;
    c.vertical_fov_deg = camera_.vfov;
    out.push_back({t, c});
    std::vector<Observation> seen;
    for (const Block& b : blocks_) {
      if (!b.at) continue;
      const Eigen::Quaterniond q(Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()));
      if (chance(0.8)) {
        Segment s;
        s.centroid = *b.at + Eigen::Vector3d(uniform(-0.002, 0.002), uniform(-0.002, 0.002),
                                             uniform(-0.002, 0.002));
        s.orientation = q;
        s.extents = b.extents + Eigen::Vector3d::Constant(uniform(-0.002, 0.002));
        s.points = chance(0.15) ? 150 : 400 + static_cast<long>(rng_() % 1000);
        s.hsv = {0, 0.5, 0.5};
        seen.push_back({t, s});
      }
      for (const bool hs : {false, true}) {
        if (!chance(0.45)) continue;
        Recognition r;
        r.source = hs ? "linemod_hs" : "linemod";
        r.type = b.type;
        r.color = hs ? b.color : kUnknown;
        r.size = chance(0.15) ? kUnknown : b.size;
        r.position = *b.at + Eigen::Vector3d(uniform(-0.003, 0.003), uniform(-0.003, 0.003),
                                             uniform(-0.003, 0.003));
        r.orientation = q;
        r.extents = b.extents;
        r.similarity = uniform(0.93, 1.0);
        seen.push_back({t, r});
      }
    }
    std::shuffle(seen.begin(), seen.end(), rng_);
    out.insert(out.end(), seen.begin(), seen.end());
    out.push_back({t, Tick{}});
  }

  std::mt19937_64 rng_;
  Camera camera_;
  std::vector<Block> blocks_;
  double t_ = 0;
};

std::string describe(const Observation& o) {
  std::ostringstream s;
  s << "t=" << o.t << " ";
  if (const auto* r = std::get_if<Recognition>(&o.what)) {
    s << "recognition " << r->source << " " << r->type << " " << r->color << " " << r->size
      << " at " << r->position.transpose() << " sim " << r->similarity;
  } else if (const auto* g = std::get_if<Segment>(&o.what)) {
    s << "segment at " << g->centroid.transpose() << " points " << g->points;
  } else if (std::holds_alternative<CameraPose>(o.what)) {
    s << "camera";
  } else {
    s << "tick";
  }
  return s.str();
}

// The KB and the reference, object by object; empty when they agree.
std::string differences(const WorldModel& model, const Reference& reference) {
  std::ostringstream out;
  std::map<std::string, ObjectState> kb;
  for (const ObjectState& o : model.objects()) kb[o.id] = o;
  for (const auto& [id, b] : reference.objects()) {
    auto it = kb.find(id);
    if (it == kb.end()) {
      out << id << " (" << b.type << " " << b.color << " " << b.size << ") is not in the KB\n";
      continue;
    }
    const ObjectState& o = it->second;
    if (o.type != b.type || o.color != b.color || o.size != b.size)
      out << id << ": KB " << o.type << " " << o.color << " " << o.size << ", reference " << b.type
          << " " << b.color << " " << b.size << "\n";
    if (o.in_scene != b.in_scene)
      out << id << ": KB in_scene " << o.in_scene << ", reference " << b.in_scene << "\n";
    if (o.confidence != b.confidence)
      out << id << ": KB confidence " << o.confidence << ", reference " << b.confidence << "\n";
    if (o.position != b.position)
      out << id << ": KB at " << o.position.transpose() << ", reference " << b.position.transpose()
          << "\n";
    if (o.orientation.coeffs() != b.orientation.coeffs())
      out << id << ": KB orientation " << o.orientation.coeffs().transpose() << ", reference "
          << b.orientation.coeffs().transpose() << "\n";
    if (o.extents != b.extents)
      out << id << ": KB extents " << o.extents.transpose() << ", reference "
          << b.extents.transpose() << "\n";
    if (o.last_seen != b.last_seen)
      out << id << ": KB last seen " << (o.last_seen ? std::to_string(*o.last_seen) : "never")
          << ", reference " << b.last_seen << "\n";
    kb.erase(it);
  }
  for (const auto& [id, o] : kb)
    out << id << " (" << o.type << " " << o.color << " " << o.size << ") is only in the KB\n";
  return out.str();
}

class IdentityAgainstAReference : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(IdentityAgainstAReference, EveryObservationLeavesTheObjectsTheReferenceHas) {
  Episode episode(GetParam());
  WorldModel model(SCENEKB_TABLETOP_RULES);
  Reference reference(episode.camera());
  std::vector<std::string> recent;
  for (int step = 0; step < 40; ++step) {
    for (const Observation& o : episode.step()) {
      model.observe(o);
      reference.observe(o);
      recent.push_back(describe(o));
      if (recent.size() > 12) recent.erase(recent.begin());
      const std::string diff = differences(model, reference);
      if (!diff.empty()) {
        std::string context;
        for (const std::string& line : recent) context += "  " + line + "\n";
        FAIL() << "step " << step << ", after\n" << context << diff;
      }
    }
    // The scenes are flat: were anything `on` anything, `expected` would differ from the
    // reference's for reasons it does not model.
    for (const Relation& r : model.relations()) ASSERT_NE(r.name, "on") << r.to_string();
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, IdentityAgainstAReference, ::testing::Range<std::uint64_t>(1, 41));

}  // namespace
}  // namespace scenekb::kb
