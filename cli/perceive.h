// `scenekb perceive`: one frame (a PCD cloud, or a depth + colour image pair) through
// perception: the table, the segments, the recognitions of the models of a model file (when
// one is given), and the relations the rule file derives from the segments.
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
  // Recognition: none without a model file.
  std::string models;                 // the model file (perception/model_file.h)
  std::string templates;              // trained templates to load instead of training
  std::string save_templates;         // where to save the templates trained
  double threshold = 0.95;            // LINE-MOD's similarity, 0..1
  std::string source = "linemod_hs";  // or "linemod" (shape only, colour unknown)
};

/// Exit status: 0 done (even when no table is found: that is reported), 1 an input that
/// cannot be read or a rule file that does not load, 2 a wrong command line.
int perceive(const PerceiveOptions& options, std::ostream& out, std::ostream& err);

/// The rule file `perceive` uses without --rules: rules/tabletop.yaml under the working
/// directory, else the installed copy. Empty if neither exists.
std::string default_rules_path();

}  // namespace scenekb::cli
