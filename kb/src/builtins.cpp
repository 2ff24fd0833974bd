// Flat-argument wrappers of the geometry for rules (see builtins.h).
#include "scenekb/kb/builtins.h"

#include <cmath>
#include <string>

#include "scenekb/kb/geometry.h"

namespace scenekb::kb {

namespace {

using engine::BuiltinError;
using engine::Term;
using Args = std::span<const Term>;

double number(Args args, std::size_t i) {
  const Term& t = args[i];
  if (!t.is_number()) {
    throw BuiltinError("argument " + std::to_string(i + 1) + " must be a number");
  }
  return t.to_double();
}

Eigen::Quaterniond quaternion(Args args, std::size_t at) {
  const Eigen::Quaterniond q(number(args, at), number(args, at + 1), number(args, at + 2),
                             number(args, at + 3));
  const double norm = q.norm();
  if (!std::isfinite(norm)) throw BuiltinError("a quaternion too large to normalise");
  if (!(norm > 1e-12)) throw BuiltinError("a zero quaternion is no orientation");
  return q.normalized();
}

Eigen::Vector3d extents(Args args, std::size_t at) {
  Eigen::Vector3d e(number(args, at), number(args, at + 1), number(args, at + 2));
  if (e.minCoeff() < 0) throw BuiltinError("a box's extents cannot be negative");
  return e;
}

// A box written as x, y, qw, qx, qy, qz, ex, ey, ez: its footprint does not depend on z.
OrientedBox footprint_box(Args args, std::size_t at) {
  OrientedBox b;
  b.centre = {number(args, at), number(args, at + 1), 0};
  b.orientation = quaternion(args, at + 2);
  b.extents = extents(args, at + 6);
  return b;
}

// z, qw, qx, qy, qz, ex, ey, ez: enough for its lowest and highest points.
OrientedBox vertical_box(Args args) {
  OrientedBox b;
  b.centre = {0, 0, number(args, 0)};
  b.orientation = quaternion(args, 1);
  b.extents = extents(args, 5);
  return b;
}

Term truth(bool b) { return Term::integer(b ? 1 : 0); }

}  // namespace

void add_geometry(engine::Builtins& builtins) {
  builtins.add("box_bottom", 8, [](Args a) { return Term::real(bottom_z(vertical_box(a))); });
  builtins.add("box_top", 8, [](Args a) { return Term::real(top_z(vertical_box(a))); });
  builtins.add("footprint_overlap", 18, [](Args a) {
    return Term::real(footprint_overlap(footprint_box(a, 0), footprint_box(a, 9)));
  });
  builtins.add("footprint_gap", 18, [](Args a) {
    return Term::real(footprint_gap(footprint_box(a, 0), footprint_box(a, 9)));
  });
  builtins.add("in_box", 13, [](Args a) {
    OrientedBox b;
    b.centre = {number(a, 3), number(a, 4), number(a, 5)};
    b.orientation = quaternion(a, 6);
    b.extents = extents(a, 10);
    return truth(contains(b, {number(a, 0), number(a, 1), number(a, 2)}));
  });
  builtins.add("in_view", 15, [](Args a) {
    FieldOfView v;
    v.position = {number(a, 3), number(a, 4), number(a, 5)};
    v.orientation = quaternion(a, 6);
    v.horizontal_deg = number(a, 10);
    v.vertical_deg = number(a, 11);
    v.margin_deg = number(a, 12);
    v.near = number(a, 13);
    v.far = number(a, 14);
    return truth(in_view(v, {number(a, 0), number(a, 1), number(a, 2)}));
  });
}

}  // namespace scenekb::kb
