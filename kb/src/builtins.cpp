// The geometry of kb/geometry.h as rule built-ins (see builtins.h). Each function has a form
// over records (a box as one value) and, where older rule files use one, the flat form they
// were written against.
#include "scenekb/kb/builtins.h"

#include <cmath>
#include <string>

#include "scenekb/kb/geometry.h"

namespace scenekb::kb {

namespace {

using engine::BuiltinError;
using engine::Parameter;
using engine::Signature;
using engine::Term;
using Args = std::span<const Term>;

constexpr double kDegree = M_PI / 180;

double number(Args args, std::size_t i) {
  const Term& t = args[i];
  if (!t.is_number()) {
    throw BuiltinError("argument " + std::to_string(i + 1) + " must be a number");
  }
  return t.to_double();
}

Eigen::Vector3d point(Args args, std::size_t at) {
  return {number(args, at), number(args, at + 1), number(args, at + 2)};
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
  Eigen::Vector3d e = point(args, at);
  if (e.minCoeff() < 0) throw BuiltinError("a box's extents cannot be negative");
  return e;
}

// A box record: x, y, z, qw, qx, qy, qz, ex, ey, ez.
OrientedBox box(Args args, std::size_t at) {
  return {point(args, at), quaternion(args, at + 3), extents(args, at + 7)};
}

// The flat form's footprint: x, y, qw, qx, qy, qz, ex, ey, ez (z does not matter).
OrientedBox footprint_box(Args args, std::size_t at) {
  return {
      {number(args, at), number(args, at + 1), 0}, quaternion(args, at + 2), extents(args, at + 6)};
}

// The flat form's vertical box: z, qw, qx, qy, qz, ex, ey, ez.
OrientedBox vertical_box(Args args) {
  return {{0, 0, number(args, 0)}, quaternion(args, 1), extents(args, 5)};
}

// A camera record: x, y, z, qw, qx, qy, qz, hfov, vfov (degrees).
FieldOfView camera(Args args, std::size_t at) {
  FieldOfView v;
  v.position = point(args, at);
  v.orientation = quaternion(args, at + 3);
  v.horizontal_deg = number(args, at + 7);
  v.vertical_deg = number(args, at + 8);
  return v;
}

// The point of arguments 0..2 in the frame of the camera of arguments 3..11, in front of it.
Eigen::Vector3d seen(Args a) {
  const Eigen::Vector3d p = in_camera_frame(camera(a, 3), point(a, 0));
  if (!(p.z() > 0)) throw BuiltinError("the point is not in front of the camera");
  return p;
}

Term truth(bool b) { return Term::integer(b ? 1 : 0); }
Term real(double v) { return Term::real(v); }

// Parameters, as `scenekb builtins` lists them.
Parameter num(const char* name, const char* unit = "") { return {name, "number", 1, unit}; }
Parameter rec(const char* name, const char* type, int slots) { return {name, type, slots, ""}; }
const Parameter kPoint = rec("p", "point", 3);
const Parameter kCamera = rec("camera", "camera", 9);
Parameter box_param(const char* name) { return rec(name, "box", 10); }
Parameter footprint_param(const char* name) { return rec(name, "footprint", 9); }

Signature sig(std::vector<Parameter> params, const char* returns, const char* summary,
              const char* group) {
  return {std::move(params), returns, summary, group};
}

void add_records(engine::Builtins& b) {
  b.add_record({"point", {num("x", "m"), num("y", "m"), num("z", "m")}, "a position"});
  b.add_record({"quaternion",
                {num("w"), num("x"), num("y"), num("z")},
                "an orientation, [w, x, y, z], normalised when used (a zero one is an error)"});
  b.add_record({"dimensions",
                {num("x", "m"), num("y", "m"), num("z", "m")},
                "a box's full edge lengths, >= 0"});
  b.add_record(
      {"box",
       {rec("at", "point", 3), rec("rotation", "quaternion", 4), rec("size", "dimensions", 3)},
       "an oriented box: its centre, orientation and extents (tabletop.yaml's "
       "box(?o) is an object's pose and extents)"});
  b.add_record({"camera",
                {rec("at", "point", 3), rec("rotation", "quaternion", 4), num("hfov", "deg"),
                 num("vfov", "deg")},
                "a camera: position, orientation (camera to table; it looks along its +z, "
                "x right, y down) and full field-of-view angles (tabletop.yaml's camera())"});
  b.add_record({"footprint",
                {num("x", "m"), num("y", "m"), rec("rotation", "quaternion", 4),
                 rec("size", "dimensions", 3)},
                "a box without its z, as the older flat forms take it"});
}

}  // namespace

void add_geometry(engine::Builtins& b) {
  add_records(b);
  // Boxes, as records.
  b.add("box_bottom", sig({box_param("b")}, "number (m)", "the lowest z of the box", "geometry"),
        [](Args a) { return real(bottom_z(box(a, 0))); });
  b.add("box_top", sig({box_param("b")}, "number (m)", "the highest z of the box", "geometry"),
        [](Args a) { return real(top_z(box(a, 0))); });
  b.add("footprint_overlap",
        sig({box_param("a"), box_param("b")}, "number, 0..1",
            "the area shared by the footprints, over the smaller footprint's", "geometry"),
        [](Args a) { return real(footprint_overlap(box(a, 0), box(a, 10))); });
  b.add("footprint_gap",
        sig({box_param("a"), box_param("b")}, "number (m)",
            "the distance between the footprints on the table, 0 if they meet", "geometry"),
        [](Args a) { return real(footprint_gap(box(a, 0), box(a, 10))); });
  b.add("in_box",
        sig({kPoint, box_param("b")}, "true/false", "the point is in the box", "geometry"),
        [](Args a) { return truth(contains(box(a, 3), point(a, 0))); });
  b.add("distance",
        sig({rec("a", "point", 3), rec("b", "point", 3)}, "number (m)",
            "the straight-line distance between two points", "geometry"),
        [](Args a) { return real((point(a, 0) - point(a, 3)).norm()); });
  // The flat forms older rule files use.
  b.add("box_bottom",
        sig({num("z", "m"), rec("rotation", "quaternion", 4), rec("size", "dimensions", 3)},
            "number (m)", "the lowest z of the box (flat form, without x and y)", "geometry"),
        [](Args a) { return real(bottom_z(vertical_box(a))); });
  b.add("box_top",
        sig({num("z", "m"), rec("rotation", "quaternion", 4), rec("size", "dimensions", 3)},
            "number (m)", "the highest z of the box (flat form, without x and y)", "geometry"),
        [](Args a) { return real(top_z(vertical_box(a))); });
  b.add("footprint_overlap",
        sig({footprint_param("a"), footprint_param("b")}, "number, 0..1",
            "as above (flat form, footprints without z)", "geometry"),
        [](Args a) { return real(footprint_overlap(footprint_box(a, 0), footprint_box(a, 9))); });
  b.add("footprint_gap",
        sig({footprint_param("a"), footprint_param("b")}, "number (m)",
            "as above (flat form, footprints without z)", "geometry"),
        [](Args a) { return real(footprint_gap(footprint_box(a, 0), footprint_box(a, 9))); });
  // The camera.
  b.add(
      "in_view",
      sig({kPoint, kCamera, num("margin", "deg"), num("near", "m"), num("far", "m")}, "true/false",
          "the point is in the camera's field of view, narrowed by margin on every side, "
          "between near and far",
          "camera"),
      [](Args a) {
        FieldOfView v = camera(a, 3);
        v.margin_deg = number(a, 12);
        v.near = number(a, 13);
        v.far = number(a, 14);
        return truth(in_view(v, point(a, 0)));
      });
  const auto frame = [&b](const char* name, const char* summary, int axis) {
    b.add(name, sig({kPoint, kCamera}, "number (m)", summary, "camera"),
          [axis](Args a) { return real(in_camera_frame(camera(a, 3), point(a, 0))[axis]); });
  };
  frame("camera_x", "the point's x in the camera's frame: to the right of the view's centre", 0);
  frame("camera_y", "the point's y in the camera's frame: below the view's centre", 1);
  frame("camera_z", "the point's depth: its distance along the camera's view", 2);
  b.add("image_x",
        sig({kPoint, kCamera}, "number, -1..1 in view",
            "where the point is across the image: -1 its left edge, 1 its right (an error "
            "behind the camera)",
            "camera"),
        [](Args a) {
          const Eigen::Vector3d p = seen(a);
          return real(p.x() / p.z() / std::tan(number(a, 10) / 2 * kDegree));
        });
  b.add("image_y",
        sig({kPoint, kCamera}, "number, -1..1 in view",
            "where the point is down the image: -1 its top edge, 1 its bottom", "camera"),
        [](Args a) {
          const Eigen::Vector3d p = seen(a);
          return real(p.y() / p.z() / std::tan(number(a, 11) / 2 * kDegree));
        });
  b.add("bearing",
        sig({kPoint, kCamera}, "number (deg)",
            "the point's direction from the camera, right of the view's centre (left is "
            "negative)",
            "camera"),
        [](Args a) {
          const Eigen::Vector3d p = in_camera_frame(camera(a, 3), point(a, 0));
          return real(std::atan2(p.x(), p.z()) / kDegree);
        });
}

}  // namespace scenekb::kb
