#include "experiment_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "scenekb/perception/plot.h"

namespace scenekb::cli {

namespace {

namespace sp = scenekb::perception;

std::string fixed(double x, int digits = 1) {
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", digits, x);
  return s;
}

std::string percent(double part, double whole) {
  return whole > 0 ? fixed(100 * part / whole, 1) + " %" : "-";
}

// The trials by variant, in the order the variants first appear.
std::vector<std::pair<std::string, std::vector<const TrialResult*>>> by_variant(
    const std::vector<TrialResult>& results) {
  std::vector<std::pair<std::string, std::vector<const TrialResult*>>> out;
  for (const TrialResult& r : results) {
    if (!r.error.empty()) continue;
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const auto& v) { return v.first == r.trial.variant; });
    if (it == out.end()) {
      out.emplace_back(r.trial.variant, std::vector<const TrialResult*>{});
      it = out.end() - 1;
    }
    it->second.push_back(&r);
  }
  return out;
}

const std::vector<const TrialResult*>* trials_of(
    const std::vector<std::pair<std::string, std::vector<const TrialResult*>>>& groups,
    const std::string& variant) {
  for (const auto& [name, trials] : groups)
    if (name == variant) return &trials;
  return nullptr;
}

// The mean over trials of `measure` at the step after which `n` modelled blocks are on the
// table (the first such step); trials that never get there are left out.
template <class Measure>
double mean_at(const std::vector<const TrialResult*>& trials, std::size_t n, Measure measure) {
  double sum = 0;
  int count = 0;
  for (const TrialResult* t : trials) {
    for (const StepMeasure& s : t->steps) {
      if (s.score.modelled() != n || s.placed.empty()) continue;
      sum += measure(s);
      ++count;
      break;
    }
  }
  return count > 0 ? sum / count : 0;
}

double found(const StepMeasure& s) { return static_cast<double>(s.score.found()); }
double right(const StepMeasure& s) { return static_cast<double>(s.score.right()); }
double extra(const StepMeasure& s) { return static_cast<double>(s.score.extra.size()); }

// The KB id each block was matched to at this step.
std::map<std::string, std::string> ids(const StepMeasure& s) {
  std::map<std::string, std::string> out;
  for (const sp::BlockMatch& b : s.score.blocks)
    if (b.kb_id) out[b.name] = *b.kb_id;
  return out;
}

bool holds(const std::vector<kb::Relation>& relations, const std::string& name,
           const std::string& a, const std::string& b) {
  return std::any_of(relations.begin(), relations.end(), [&](const kb::Relation& r) {
    return r.name == name && r.args.size() == 2 && r.args[0].is_symbol() && r.args[1].is_symbol() &&
           r.args[0].symbol_name() == a && r.args[1].symbol_name() == b;
  });
}

std::size_t count_named(const std::vector<kb::Relation>& relations, const std::string& name) {
  return static_cast<std::size_t>(std::count_if(
      relations.begin(), relations.end(), [&](const kb::Relation& r) { return r.name == name; }));
}

std::string csv_rows(const std::vector<TrialResult>& results) {
  std::string csv =
      "experiment,variant,seed,step,blocks,found,right,extra,on_relations,frames,false_"
      "recognitions\n";
  for (const TrialResult& r : results) {
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
      const StepMeasure& s = r.steps[k];
      csv += r.trial.experiment + "," + r.trial.variant + "," + std::to_string(r.trial.seed) + "," +
             std::to_string(k + 1) + "," + std::to_string(s.score.modelled()) + "," +
             std::to_string(s.score.found()) + "," + std::to_string(s.score.right()) + "," +
             std::to_string(s.score.extra.size()) + "," +
             std::to_string(count_named(s.relations, "on")) + "," + std::to_string(r.frames) + "," +
             std::to_string(r.false_recognitions) + "\n";
    }
  }
  return csv;
}

// Per variant: the share of block-frames each source saw the block on, and of those each
// recognising source named right.
std::string evidence_table(const std::vector<TrialResult>& results) {
  std::set<std::string> sources;
  for (const TrialResult& t : results)
    for (const auto& [name, e] : t.evidence)
      for (const auto& [source, n] : e.right_by) sources.insert(source);
  std::string md =
      "\nWhat perception saw, over every frame each block was on the table (all seeds): "
      "its centre in a segment's box; a recognition within 3 cm; one with its type, colour "
      "and size, by any source and by each.\n\n| variant | block-frames | in a segment | "
      "recognised | recognised right |";
  std::string rule = "|---|---|---|---|---|";
  for (const std::string& source : sources) {
    md += " right by " + source + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (const auto& [variant, trials] : by_variant(results)) {
    BlockEvidence sum;
    for (const TrialResult* t : trials)
      for (const auto& [name, e] : t->evidence) {
        if (name.rfind("clutter", 0) == 0) continue;
        sum.frames += e.frames;
        sum.in_segment += e.in_segment;
        sum.recognised += e.recognised;
        sum.recognised_right += e.recognised_right;
        for (const auto& [source, n] : e.right_by) sum.right_by[source] += n;
      }
    const auto frames = static_cast<double>(sum.frames);
    md += "| " + variant + " | " + std::to_string(sum.frames) + " | " +
          percent(static_cast<double>(sum.in_segment), frames) + " | " +
          percent(static_cast<double>(sum.recognised), frames) + " | " +
          percent(static_cast<double>(sum.recognised_right), frames) + " |";
    for (const std::string& source : sources)
      md += " " + percent(static_cast<double>(sum.right_by[source]), frames) + " |";
    md += "\n";
  }
  return md;
}

std::string failures(const std::vector<TrialResult>& results) {
  std::string md;
  for (const TrialResult& r : results)
    if (!r.error.empty()) md += "- trial " + r.trial.name() + " did not run: " + r.error + "\n";
  return md.empty() ? md : "\n" + md;
}

std::size_t seeds_of(const std::vector<TrialResult>& results) {
  std::set<std::uint64_t> seeds;
  for (const TrialResult& r : results) seeds.insert(r.trial.seed);
  return seeds.size();
}

// Rows of the registration table: after each block, found / right / extra with the
// exemption and without it.
std::string registration_rows(const std::string& layout,
                              const std::vector<const TrialResult*>& with,
                              const std::vector<const TrialResult*>& without) {
  std::string md;
  for (std::size_t n = 1; n <= 6; ++n)
    md += "| " + layout + " | " + std::to_string(n) + " | " + fixed(mean_at(with, n, found)) +
          " | " + fixed(mean_at(with, n, right)) + " | " + fixed(mean_at(with, n, extra)) + " | " +
          fixed(mean_at(without, n, found)) + " | " + fixed(mean_at(without, n, right)) + " | " +
          fixed(mean_at(without, n, extra)) + " |\n";
  return md;
}

Report registration(const std::vector<TrialResult>& results, const std::string& dir) {
  Report rep;
  const auto groups = by_variant(results);
  const std::string head =
      "| layout | blocks | found | right | extra | found, no exemption | right, no "
      "exemption | extra, no exemption |\n|---|---|---|---|---|---|---|---|\n";
  std::string ours, papers;
  for (const char* layout : {"horizontal", "away", "towards", "diagonal"}) {
    const std::string alone = std::string(layout) + " linemod_hs alone";
    const auto* with = trials_of(groups, layout);
    const auto* without = trials_of(groups, std::string(layout) + " no exemption");
    const auto* alone_with = trials_of(groups, alone);
    const auto* alone_without = trials_of(groups, alone + " no exemption");
    if (with == nullptr || without == nullptr || alone_with == nullptr || alone_without == nullptr)
      continue;
    sp::Plot plot;
    plot.title = std::string("Registration, ") + layout + " row";
    plot.x_label = "blocks placed";
    plot.y_label = "blocks in the KB";
    plot.x_min = 1, plot.x_max = 6, plot.y_min = 0, plot.y_max = 7;
    sp::PlotSeries ideal{"every block", {150, 150, 150}, {}, true};
    sp::PlotSeries found_with{"found", {30, 90, 200}, {}, false};
    sp::PlotSeries right_with{"found, right attributes", {30, 160, 60}, {}, false};
    sp::PlotSeries extra_with{"extra objects", {230, 150, 20}, {}, false};
    sp::PlotSeries found_alone{"found, LINE-MOD&HS alone", {200, 40, 40}, {}, false};
    sp::PlotSeries found_alone_without{
        "found, LINE-MOD&HS alone, no segmentation exemption", {200, 40, 40}, {}, true};
    for (std::size_t n = 1; n <= 6; ++n) {
      const double x = static_cast<double>(n);
      ideal.points.emplace_back(x, x);
      found_with.points.emplace_back(x, mean_at(*with, n, found));
      right_with.points.emplace_back(x, mean_at(*with, n, right));
      extra_with.points.emplace_back(x, mean_at(*with, n, extra));
      found_alone.points.emplace_back(x, mean_at(*alone_with, n, found));
      found_alone_without.points.emplace_back(x, mean_at(*alone_without, n, found));
    }
    ours += registration_rows(layout, *with, *without);
    papers += registration_rows(layout, *alone_with, *alone_without);
    plot.series = {ideal, found_with, right_with, extra_with, found_alone, found_alone_without};
    const std::string file = std::string("registration_") + layout + ".png";
    sp::write_plot((std::filesystem::path(dir) / file).string(), plot);
    rep.plots.push_back(file);
  }
  rep.markdown =
      "## Registration (the paper's Fig. 6)\n\nSix touching cubes placed one by one; "
      "after each, the mean over " +
      std::to_string(seeds_of(results)) +
      " seeds of the blocks with a KB object within 3 cm (found), of those with the "
      "block's type, colour and size (right), and of KB objects in the scene matched "
      "to no block (extra), with the segmentation exemption and without it.\n\n"
      "### With the segment classifier (scenekb's perception)\n\n" +
      head + ours +
      "\n### LINE-MOD&HS alone (the paper's perception)\n\nThe segment classifier off: "
      "only LINE-MOD&HS names blocks, so a block it does not recognise is kept, if at all, "
      "by the segmentation exemption alone.\n\n" +
      head + papers;
  rep.markdown += evidence_table(results) + failures(results);
  rep.csv = csv_rows(results);
  return rep;
}

Report stacks(const std::vector<TrialResult>& results, const std::string& dir) {
  Report rep;
  const auto groups = by_variant(results);
  rep.markdown =
      "## Stacks (the paper's on-relation success, Section IV)\n\nSix cubes stacked "
      "one by one; after each layer, over " +
      std::to_string(seeds_of(results)) +
      " seeds: the share of the expected `on` relations (each block on the one "
      "below, between the KB objects matched to them) that hold, the KB objects in "
      "the scene per block, and the `on` relations that hold but are not expected "
      "(mean).\n\n| layers | on present | KB objects / blocks | spurious on | found | "
      "right | on present, no exemption | found, no exemption |\n"
      "|---|---|---|---|---|---|---|---|\n";
  sp::Plot plot;
  plot.title = "Stacks: expected on relations present";
  plot.x_label = "layers";
  plot.y_label = "% of expected on";
  plot.x_min = 2, plot.x_max = 6, plot.y_min = 0, plot.y_max = 105;
  std::vector<sp::PlotSeries> series;
  for (const char* variant : {"stack", "stack no exemption"}) {
    const auto* trials = trials_of(groups, variant);
    if (trials == nullptr) continue;
    sp::PlotSeries line{
        variant == std::string("stack") ? "with the segmentation exemption" : "without it",
        variant == std::string("stack") ? sp::Rgb{30, 90, 200} : sp::Rgb{200, 40, 40},
        {},
        variant != std::string("stack")};
    for (std::size_t n = 2; n <= 6; ++n) {
      double present = 0, expected = 0;
      for (const TrialResult* t : *trials) {
        for (const StepMeasure& s : t->steps) {
          if (s.score.modelled() != n || s.placed.empty()) continue;
          const std::map<std::string, std::string> id = ids(s);
          for (std::size_t k = 1; k < n; ++k) {
            expected += 1;
            const auto upper = id.find("b" + std::to_string(k + 1));
            const auto lower = id.find("b" + std::to_string(k));
            if (upper != id.end() && lower != id.end() &&
                holds(s.relations, "on", upper->second, lower->second))
              present += 1;
          }
          break;
        }
      }
      line.points.emplace_back(static_cast<double>(n), expected > 0 ? 100 * present / expected : 0);
    }
    series.push_back(line);
  }
  const auto* with = trials_of(groups, "stack");
  const auto* without = trials_of(groups, "stack no exemption");
  for (std::size_t n = 2; with != nullptr && n <= 6; ++n) {
    const auto objects = [n](const StepMeasure& s) {
      return static_cast<double>(s.score.found() + s.score.extra.size()) / static_cast<double>(n);
    };
    const auto spurious = [n](const StepMeasure& s) {
      return static_cast<double>(count_named(s.relations, "on")) - static_cast<double>(n - 1);
    };
    const double present_with = series[0].points[n - 2].y();
    rep.markdown += "| " + std::to_string(n) + " | " + fixed(present_with) + " % | " +
                    fixed(mean_at(*with, n, objects), 2) + " | " +
                    fixed(std::max(0.0, mean_at(*with, n, spurious))) + " | " +
                    fixed(mean_at(*with, n, found)) + " | " + fixed(mean_at(*with, n, right)) +
                    " | " + (without != nullptr ? fixed(series[1].points[n - 2].y()) + " %" : "-") +
                    " | " + (without != nullptr ? fixed(mean_at(*without, n, found)) : "-") +
                    " |\n";
  }
  plot.series = series;
  sp::write_plot((std::filesystem::path(dir) / "stacks.png").string(), plot);
  rep.plots.push_back("stacks.png");
  rep.markdown +=
      "\n(spurious on: `on` relations beyond the n - 1 a stack of n has, when "
      "positive; an expected one missing counts in the share instead.)\n";
  rep.markdown += evidence_table(results) + failures(results);
  rep.csv = csv_rows(results);
  return rep;
}

Report identity(const std::vector<TrialResult>& results, const std::string& /*dir*/) {
  Report rep;
  rep.markdown =
      "## Identity (the paper's Fig. 7 and 8)\n\nSeven objects registered, all "
      "removed, put back one by one in a shuffled order 2 cm off. Per return: the "
      "KB object found there (within 3 cm) has the id the object had before it was "
      "removed (own id), another object's, a new one, or none is found.\n\n";
  for (const auto& [variant, trials] : by_variant(results)) {
    struct Outcome {
      int own = 0, other = 0, fresh = 0, none = 0, unregistered = 0;
    };
    std::map<std::string, Outcome> outcomes;
    std::string lost;  // one line per return that did not get its own id, to trace it
    for (const TrialResult* t : trials) {
      std::map<std::string, std::string> registered;
      bool removed = false;
      for (std::size_t k = 0; k < t->steps.size(); ++k) {
        const StepMeasure& s = t->steps[k];
        if (!removed && !s.removed.empty()) {
          removed = true;
          if (k > 0) registered = ids(t->steps[k - 1]);
          continue;
        }
        if (!removed) continue;
        for (const std::string& name : s.placed) {
          Outcome& o = outcomes[name];
          const sp::BlockMatch* b = s.score.block(name);
          const std::string where = "- seed " + std::to_string(t->trial.seed) + ", step " +
                                    std::to_string(k + 1) + ", " + name;
          if (registered.count(name) == 0) {
            ++o.unregistered;
            lost += where + ": never had an id before it was removed\n";
          } else if (b == nullptr || !b->kb_id) {
            ++o.none;
            lost += where + " (was " + registered[name] + "): no KB object within 3 cm\n";
          } else if (*b->kb_id == registered[name]) {
            ++o.own;
          } else {
            const bool another = std::any_of(registered.begin(), registered.end(),
                                             [&](const auto& r) { return r.second == *b->kb_id; });
            ++(another ? o.other : o.fresh);
            lost += where + " (was " + registered[name] + "): got " + *b->kb_id +
                    (another ? ", another object's\n" : ", a new id\n");
          }
        }
      }
    }
    const auto row = [](const std::string& name, const Outcome& o) {
      return "| " + name + " | " + std::to_string(o.own) + " | " + std::to_string(o.other) + " | " +
             std::to_string(o.fresh) + " | " + std::to_string(o.none) + " | " +
             std::to_string(o.unregistered) + " |\n";
    };
    Outcome total;
    std::string rows;
    for (const auto& [name, o] : outcomes) {
      rows += row(name, o);
      total.own += o.own, total.other += o.other, total.fresh += o.fresh, total.none += o.none,
          total.unregistered += o.unregistered;
    }
    const int returns = total.own + total.other + total.fresh + total.none + total.unregistered;
    rep.markdown += "### " + variant + ": " + std::to_string(total.own) + " of " +
                    std::to_string(returns) + " returns get their own id\n\n";
    rep.markdown +=
        "| object | own id | another's id | new id | not found | not registered |\n"
        "|---|---|---|---|---|---|\n";
    rep.markdown += rows;
    rep.markdown += row("all", total);
    rep.markdown += lost.empty() ? "\n" : "\nReturns without their own id:\n\n" + lost + "\n";
  }
  rep.markdown += evidence_table(results) + failures(results);
  rep.csv = csv_rows(results);
  return rep;
}

Report threshold(const std::vector<TrialResult>& results, const std::string& dir) {
  Report rep;
  rep.markdown =
      "## LINE-MOD threshold (the paper's Fig. 5)\n\nThe horizontal row of six with "
      "clutter behind it (a yellow box, a red box of no block's shape, a purple "
      "cylinder), at each threshold (LINE-MOD's, and the rules' min_similarity with "
      "it); after the sixth block, the mean over " +
      std::to_string(seeds_of(results)) +
      " seeds. Clutter taken for a block: a clutter object whose KB object has a "
      "type other than unknown. False recognitions: recognitions within 3 cm of no "
      "block of their type, colour and size, per frame.\n\n| threshold | found | "
      "right | extra | clutter taken for a block | false recognitions / frame |\n"
      "|---|---|---|---|---|---|\n";
  sp::Plot plot;
  plot.title = "Touching row with clutter, by LINE-MOD threshold";
  plot.x_label = "threshold";
  plot.y_label = "blocks (of 6), objects";
  plot.x_min = 0.8, plot.x_max = 0.95, plot.y_min = 0, plot.y_max = 7;
  sp::PlotSeries f{"found", {30, 90, 200}, {}, false}, r{"right", {30, 160, 60}, {}, false},
      x{"extra", {230, 150, 20}, {}, false};
  for (const auto& [variant, trials] : by_variant(results)) {
    const double t = std::stod(variant);
    double mistaken = 0, false_per_frame = 0;
    for (const TrialResult* trial : trials) {
      if (trial->steps.empty()) continue;
      mistaken += static_cast<double>(trial->steps.back().clutter_named);
      false_per_frame += static_cast<double>(trial->false_recognitions) /
                         static_cast<double>(std::max<std::size_t>(trial->frames, 1));
    }
    const auto n = static_cast<double>(trials.size());
    const double fo = mean_at(trials, 6, found), ri = mean_at(trials, 6, right),
                 ex = mean_at(trials, 6, extra);
    f.points.emplace_back(t, fo);
    r.points.emplace_back(t, ri);
    x.points.emplace_back(t, ex);
    rep.markdown += "| " + variant + " | " + fixed(fo) + " | " + fixed(ri) + " | " + fixed(ex) +
                    " | " + fixed(mistaken / n) + " | " + fixed(false_per_frame / n, 2) + " |\n";
  }
  std::sort(f.points.begin(), f.points.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x(); });
  std::sort(r.points.begin(), r.points.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x(); });
  std::sort(x.points.begin(), x.points.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x(); });
  plot.series = {f, r, x};
  sp::write_plot((std::filesystem::path(dir) / "threshold.png").string(), plot);
  rep.plots.push_back("threshold.png");
  rep.markdown += evidence_table(results) + failures(results);
  rep.csv = csv_rows(results);
  return rep;
}

}  // namespace

Report report(const std::string& experiment, const std::vector<TrialResult>& results,
              const std::string& dir) {
  if (experiment == "registration") return registration(results, dir);
  if (experiment == "stacks") return stacks(results, dir);
  if (experiment == "identity") return identity(results, dir);
  return threshold(results, dir);
}

}  // namespace scenekb::cli
