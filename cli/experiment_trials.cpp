#include "experiment_trials.h"

#include <algorithm>
#include <cstdio>
#include <random>
#include <sstream>

namespace scenekb::cli {

namespace {

constexpr double kCube = 0.05;   // the small cubes' edge
constexpr double kStep = 1.5;    // seconds between steps: the KB settles in well under one
constexpr double kSettle = 1.5;  // seconds after the last step

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4f", x);
  return s;
}

// The scenario's head: its models, seed and end; steps are appended after it.
std::string header(const TrialInputs& in, std::uint64_t seed, double end) {
  std::ostringstream s;
  s << "version: 1\nmodels: " << in.models_path << "\nseed: " << seed
    << "\nrate_hz: " << number(in.rate_hz) << "\nend: " << number(end) << "\nsteps:\n";
  return s.str();
}

std::string place(double t, const std::string& name, const std::string& model, double x, double y,
                  double z, double yaw_deg) {
  return "  - {t: " + number(t) + ", place: {name: " + name + ", model: " + model +
         ", position: [" + number(x) + ", " + number(y) + ", " + number(z) +
         "], yaw_deg: " + number(yaw_deg) + "}}\n";
}

// Red, green and blue in an order of the seed's, repeated: neighbours never share a colour.
std::vector<std::string> colours(std::mt19937_64& rng, std::size_t n) {
  std::vector<std::string> three = {"red", "green", "blue"};
  std::shuffle(three.begin(), three.end(), rng);
  std::vector<std::string> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) out.push_back(three[k % 3]);
  return out;
}

// Hand placement: a gap of 0.5..2 mm to the block before, a sideways offset of up to 2 mm,
// a turn of up to 3 degrees.
struct Hand {
  std::uniform_real_distribution<double> gap{0.0005, 0.002}, offset{-0.002, 0.002}, turn{-3.0, 3.0};
};

std::string row(const TrialInputs& in, std::uint64_t seed, const std::string& layout,
                const std::string& clutter) {
  std::mt19937_64 rng(seed);
  Hand hand;
  const std::vector<std::string> c = colours(rng, 6);
  std::string steps;
  double along = 0;
  for (int k = 0; k < 6; ++k) {
    if (k > 0) along += kCube + hand.gap(rng);
    const double side = hand.offset(rng);
    const double a = along - 2.5 * kCube;  // the row centred on the table
    double x = 0, y = 0;
    if (layout == "horizontal") {
      x = side, y = a;
    } else if (layout == "away") {
      x = a, y = side;
    } else if (layout == "towards") {
      x = -a, y = side;
    } else {  // diagonal: corner to corner
      x = a + side, y = a;
    }
    steps += place(kStep * k, "b" + std::to_string(k + 1), "cube_" + c[static_cast<std::size_t>(k)],
                   x, y, kCube / 2, hand.turn(rng));
  }
  return header(in, seed, kStep * 5 + kSettle) + clutter + steps;
}

}  // namespace

std::string Trial::name() const {
  std::string v = variant;
  std::replace(v.begin(), v.end(), ' ', '_');
  return experiment + "-" + v + "-seed" + std::to_string(seed);
}

std::vector<Trial> registration_trials(const TrialInputs& in) {
  std::vector<Trial> out;
  for (const char* layout : {"horizontal", "away", "towards", "diagonal"}) {
    for (bool classifier : {true, false}) {
      for (bool exemption : {true, false}) {
        for (std::uint64_t seed : in.seeds) {
          Trial t;
          t.experiment = "registration";
          t.variant = std::string(layout) + (classifier ? "" : " linemod_hs alone") +
                      (exemption ? "" : " no exemption");
          t.seed = seed;
          t.scenario = row(in, seed, layout, "");
          t.segmentation_exemption = exemption;
          t.segment_classifier = classifier;
          out.push_back(std::move(t));
        }
      }
    }
  }
  return out;
}

std::vector<Trial> stack_trials(const TrialInputs& in) {
  std::vector<Trial> out;
  for (bool exemption : {true, false}) {
    for (std::uint64_t seed : in.seeds) {
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> offset(-0.003, 0.003), turn(-5.0, 5.0);
      const std::vector<std::string> c = colours(rng, 6);
      std::string steps;
      for (int k = 0; k < 6; ++k)
        steps +=
            place(kStep * k, "b" + std::to_string(k + 1), "cube_" + c[static_cast<std::size_t>(k)],
                  offset(rng), offset(rng), kCube / 2 + kCube * k, turn(rng));
      Trial t;
      t.experiment = "stacks";
      t.variant = exemption ? "stack" : "stack no exemption";
      t.seed = seed;
      t.scenario = header(in, seed, kStep * 5 + kSettle) + steps;
      t.segmentation_exemption = exemption;
      out.push_back(std::move(t));
    }
  }
  return out;
}

std::vector<Trial> identity_trials(const TrialInputs& in) {
  struct Thing {
    const char* name;
    const char* model;
    double z;
  };
  const std::vector<Thing> things = {
      {"small_blue", "cube_blue", 0.025},      {"large_blue", "cube_blue_large", 0.035},
      {"small_green", "cube_green", 0.025},    {"large_green", "cube_green_large", 0.035},
      {"red_cylinder", "cylinder_red", 0.03},  {"green_cylinder", "cylinder_green", 0.03},
      {"blue_cylinder", "cylinder_blue", 0.03}};
  // Apart from each other: two rows across the view, 12 cm between centres.
  const double xs[] = {-0.06, 0.08};
  const double ys[] = {-0.18, -0.06, 0.06, 0.18};
  std::vector<Trial> out;
  for (bool dimmed : {false, true}) {
    for (std::uint64_t seed : in.seeds) {
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> turn(-10.0, 10.0), direction(0, 6.283185307179586);
      std::vector<std::size_t> slots = {0, 1, 2, 3, 4, 5, 6, 7};
      std::shuffle(slots.begin(), slots.end(), rng);
      std::string steps;
      struct Placed {
        double x, y;
      };
      std::vector<Placed> at;
      double t = 0;
      for (std::size_t i = 0; i < things.size(); ++i) {
        const double x = xs[slots[i] / 4], y = ys[slots[i] % 4];
        at.push_back({x, y});
        steps += place(t, things[i].name, things[i].model, x, y, things[i].z, turn(rng));
        t += 0.5;
      }
      t += kStep;
      for (const Thing& thing : things)
        steps += "  - {t: " + number(t) + ", remove: " + thing.name + "}\n";
      t += kStep;
      if (dimmed) {
        steps += "  - {t: " + number(t) + ", light: {illumination: 0.6}}\n";
        t += 0.5;
      }
      std::vector<std::size_t> order = {0, 1, 2, 3, 4, 5, 6};
      std::shuffle(order.begin(), order.end(), rng);
      for (std::size_t i : order) {
        const double a = direction(rng);
        steps += place(t, things[i].name, things[i].model, at[i].x + 0.02 * std::cos(a),
                       at[i].y + 0.02 * std::sin(a), things[i].z, turn(rng));
        t += kStep;
      }
      Trial trial;
      trial.experiment = "identity";
      trial.variant = dimmed ? "dimmed" : "same light";
      trial.seed = seed;
      trial.scenario = header(in, seed, t - kStep + kSettle) + steps;
      out.push_back(std::move(trial));
    }
  }
  return out;
}

std::vector<Trial> threshold_trials(const TrialInputs& in) {
  // Behind the row: a yellow box, a red box of another shape than any block's, a purple
  // cylinder; none is a model.
  const std::string clutter =
      "  - {t: 0, place: {name: clutter_box, box: [0.06, 0.04, 0.03], rgb: [230, 200, 30], "
      "position: [0.16, -0.12, 0.015], yaw_deg: 20}}\n"
      "  - {t: 0, place: {name: clutter_red, box: [0.09, 0.035, 0.045], rgb: [200, 30, 30], "
      "position: [0.17, 0.0, 0.0225], yaw_deg: -15}}\n"
      "  - {t: 0, place: {name: clutter_can, cylinder: {radius: 0.033, height: 0.11}, "
      "rgb: [120, 40, 160], position: [0.16, 0.13, 0.055]}}\n";
  std::vector<Trial> out;
  for (double threshold : {0.95, 0.90, 0.85, 0.80}) {
    for (std::uint64_t seed : in.seeds) {
      Trial t;
      t.experiment = "threshold";
      char v[16];
      std::snprintf(v, sizeof v, "%.2f", threshold);
      t.variant = v;
      t.seed = seed;
      t.threshold = threshold;
      t.scenario = row(in, seed, "horizontal", clutter);
      out.push_back(std::move(t));
    }
  }
  return out;
}

}  // namespace scenekb::cli
