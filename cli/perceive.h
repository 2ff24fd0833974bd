// `scenekb perceive`: one frame (a PCD cloud, or a depth + colour image pair) through
// perception: the table, the segments, and the relations the rule file derives from them.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace scenekb::cli {

struct PerceiveOptions {
  std::string cloud;                  // a PCD file, or empty with depth and color
  std::string depth, color;           // a registered image pair
  double depth_scale = 0.001;         // metres per depth unit (16-bit images)
  double fx = 525.0, fy = 525.0;      // the pair's camera (a PCD of 640x480 gets the
  std::optional<double> cx, cy;       // Kinect's); cx, cy default to the image's centre
  std::string rules;                  // the rule file; empty: rules/tabletop.yaml
  std::string clustering = "convex";  // or "euclidean"
  bool json = false;
  std::string annotate;  // write the colour image with the segments drawn
};

/// Exit status: 0 done (even when no table is found: that is reported), 1 an input that
/// cannot be read or a rule file that does not load, 2 a wrong command line.
int perceive(const PerceiveOptions& options, std::ostream& out, std::ostream& err);

/// The rule file `perceive` uses without --rules: rules/tabletop.yaml under the working
/// directory, else the installed copy. Empty if neither exists.
std::string default_rules_path();

}  // namespace scenekb::cli
