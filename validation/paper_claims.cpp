// Paper tier: the paper's tumbler and thin-incline curves compared, point by
// point, with the results of record (results/record/, filed by `granseg
// record`; record.hpp). Nothing here runs a simulation: a paper-scale run
// takes hours, so the claims read the record, and a claim with no suitable
// run there is not-run, never pass. The references are paper.toml's stated
// values; where a reference says a claim must add its own statistical error,
// the claim adds twice the standard error of its measured mean
// (Measurement::added_tolerance) and says how it was estimated.
//
// Which recorded runs a claim uses: the paper's scene (checked key by key
// from the resolved scene in summary.json; a run of the same kind with
// another value is listed as left out, with the key), the claim's range of
// size ratios, and a converged tracer (a tracer still migrating, or a drum
// with fewer than 3 kept passages, has no equilibrium to compare).
#include "claims.hpp"
#include "figures.hpp"
#include "record.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/input_error.hpp"
#include "io/sweep_file.hpp"
#include "observables/tumbler_analysis.hpp"

namespace granseg::validation {
namespace fs = std::filesystem;
namespace {

constexpr double kDrumD = 0.0485;     // tumbler inner diameter [m], both series ("2D simulations of rotating tumbler")
constexpr double kMaxTracer = 0.006;  // "Up to a diameter of d_t=6 mm, R_t are almost identical." ("Higher size ratios")
constexpr double kInclineD = 0.006;   // small beads of the inclines [m]
constexpr double kThinHmax = 0.112;   // the nath3d flow thickness [m] (caption of Fig. nath3d)
// The 2D incline ("2D simulations of flows on an incline"): slope 20 deg,
// flows of h_max = 0.12, 0.24 and 0.36 m, 160 d long and 300 d from d_t/d = 8.
constexpr double kIncline2dSlope = 20.0;
constexpr std::array<double, 3> kIncline2dHmax = {0.12, 0.24, 0.36};
constexpr double kIncline2dLongFrom = 8.0;
constexpr double kSizeEffect = 0.04;  // tumbler2d_tracer_size_effect_upto6mm's bound, read from the reference

double num(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }
bool same(double a, double b, double rel = 1e-6) { return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)); }

// ---- which runs ------------------------------------------------------------

enum class Kind { tumbler2d, tumbler3d, nath3d, incline2d };

bool is_tumbler(Kind k) { return k == Kind::tumbler2d || k == Kind::tumbler3d; }

const char* kind_words(Kind k) {
  switch (k) {
    case Kind::tumbler2d: return "2D tumbler (D = 48.5 mm, 15 rpm, half-filled, one tracer)";
    case Kind::tumbler3d: return "3D tumbler (D = 48.5 mm, 15 rpm, half-filled, one tracer)";
    case Kind::nath3d: return "thin 3D incline (nath3d: d = 6 mm, 23 deg, h_max = 0.112 m, 20d x 20d or 40d x 40d, one tracer)";
    case Kind::incline2d:
      return "2D incline (d = 6 mm, 20 deg, 160 d long, 300 d from d_t/d = 8, one tracer)";
  }
  return "?";
}

bool is_kind(const RecordedRun& r, Kind k) {
  const auto type = r.scene("scene", "type"), dim = r.scene("scene", "dimension");
  if (!type.is_string() || !dim.is_number()) return false;
  if (k == Kind::nath3d) return type == "incline" && dim == 3;
  if (k == Kind::incline2d) return type == "incline" && dim == 2;
  return type == "tumbler" && dim == (k == Kind::tumbler2d ? 2 : 3);
}

// One of the 2D incline's three flow thicknesses in the paper (h_max 0.12, 0.24, 0.36 m).
bool is_paper_flow_thickness(double t) {
  return std::any_of(kIncline2dHmax.begin(), kIncline2dHmax.end(), [t](double v) { return same(t, v); });
}

// The scene keys a run must have to be the paper's case, with the paper's
// value; a run of the right kind that differs is left out naming the key.
// `hmax`: the 2D incline's flow thickness a claim wants (NaN: any of the
// paper's three).
std::string scene_mismatch(const RecordedRun& r, Kind k, double hmax = NAN) {
  struct Want { const char* table; const char* key; double value; };
  std::vector<Want> want;
  if (k == Kind::nath3d)
    want = {{"scene", "slope_deg", 23.0}, {"incline", "thickness", kThinHmax}, {"beads", "diameter", kInclineD},
            {"tracers", "count", 1}, {"tracers", "volume_fraction", 0}};
  else if (k == Kind::incline2d)
    want = {{"scene", "slope_deg", kIncline2dSlope}, {"beads", "diameter", kInclineD}, {"tracers", "count", 1},
            {"tracers", "volume_fraction", 0}};
  else
    want = {{"tumbler", "inner_diameter", kDrumD}, {"tumbler", "rpm", 15.0}, {"tumbler", "fill_fraction", 0.5},
            {"tracers", "count", 1}, {"tracers", "volume_fraction", 0}};
  for (const Want& w : want) {
    const double v = num(r.scene(w.table, w.key));
    if (!(w.value == 0 ? v == 0 : same(v, w.value)))
      return fmt::format("{}.{} = {} (the paper's: {})", w.table, w.key, r.scene(w.table, w.key).dump(), w.value);
  }
  if (k == Kind::nath3d) {
    const double L = num(r.scene("incline", "length")), W = num(r.scene("incline", "width"));
    if (!(L == W && (L == 20 || L == 40)))
      return fmt::format("domain {} d x {} d (the paper's: 20d x 20d or 40d x 40d)", L, W);
  }
  if (k == Kind::incline2d) {
    const double t = num(r.scene("incline", "thickness"));
    if (std::isnan(hmax) ? !is_paper_flow_thickness(t) : !same(t, hmax))
      return std::isnan(hmax) ? fmt::format("incline.thickness = {} (the paper's: 0.12, 0.24 or 0.36 m)", t)
                              : fmt::format("incline.thickness = {} (this claim's flow: {} m)", t, hmax);
    const double ratio = num(r.scene("scene", "size_ratio")), L = num(r.scene("incline", "length"));
    const double want_L = ratio >= kIncline2dLongFrom - 1e-9 ? 300 : 160;
    if (L != want_L)
      return fmt::format("domain {} d long (the paper's at d_t/d = {:g}: {} d)", L, ratio, want_L);
  }
  return "";
}

// A 2D incline run of another of the paper's three flow thicknesses than
// `hmax`: a point of another curve, which a claim on this one does not list
// (a thickness that is none of the three is left out, naming the key).
bool another_paper_flow(const RecordedRun& r, Kind k, double hmax) {
  if (k != Kind::incline2d || std::isnan(hmax)) return false;
  const double t = num(r.scene("incline", "thickness"));
  return !same(t, hmax) && is_paper_flow_thickness(t);
}

struct Candidate {
  const RecordedRun* run = nullptr;
  nlohmann::json tracer;   // summary.json tracers[0]
  double ratio = NAN;      // d_t/d
  double tracer_d = NAN;   // [m]
  double d = NAN;          // small-bead diameter [m]
};

struct Selection {
  std::shared_ptr<const std::vector<RecordedRun>> record;  // what the candidates point into
  std::vector<Candidate> used;
  nlohmann::json left_out = nlohmann::json::array();
  nlohmann::json of_record = nlohmann::json::array();

  nlohmann::json details() const {
    return {{"record", record_dir()}, {"of_record", of_record}, {"left_out", left_out}};
  }
};

struct Filter {
  Kind kind;
  double lo = 0, hi = 1e9;                    // size ratios kept, inclusive
  std::string range_words;                    // "d_t/d from 16 to 33"
  double max_tracer = kMaxTracer;             // [m], tumblers only
  std::function<std::string(const Candidate&)> extra = {};  // another reason to leave a run out
  bool needs_equilibrium = true;  // false: a claim on the bed itself, whether or not the tracer converged
  double hmax = NAN;              // the 2D incline's flow thickness [m] (NaN: any of the paper's three)
};

// "; left out NAME: why" for each run of the kind a claim could not use.
std::string left_out_words(const nlohmann::json& details) {
  std::string words;
  for (const auto& l : details.value("left_out", nlohmann::json::array()))
    words += fmt::format("; left out {}: {}", l["name"].get<std::string>(), l["reason"].get<std::string>());
  return words;
}

// Runs of the record (record_dir()) a claim uses; NotRun when there are none.
Selection select_runs(const Filter& f) {
  Selection s;
  s.record = std::make_shared<const std::vector<RecordedRun>>(load_record(record_dir()));
  for (const RecordedRun& r : *s.record) {
    if (!is_kind(r, f.kind)) continue;
    Candidate c{&r, r.tracer()};
    c.ratio = num(c.tracer.is_object() ? c.tracer.value("size_ratio", nlohmann::json()) : nlohmann::json());
    c.tracer_d = num(c.tracer.is_object() ? c.tracer.value("diameter", nlohmann::json()) : nlohmann::json());
    c.d = num(r.scene("beads", "diameter"));
    if (!(c.ratio >= f.lo - 1e-6 && c.ratio <= f.hi + 1e-6)) continue;  // another point of the curve: not listed
    if (another_paper_flow(r, f.kind, f.hmax)) continue;                 // another curve: not listed either
    std::string why = scene_mismatch(r, f.kind, f.hmax);
    if (why.empty() && !c.tracer.is_object()) why = "summary.json has no tracer";
    if (why.empty() && is_tumbler(f.kind) && !(c.tracer_d <= f.max_tracer * (1 + 1e-6)))
      why = fmt::format("tracer d_t = {:.4g} mm, above the {:.4g} mm this claim accepts", 1e3 * c.tracer_d, 1e3 * f.max_tracer);
    if (why.empty() && f.needs_equilibrium && !c.tracer.contains("converged"))
      why = "its summary.json says nothing about convergence (written by an older granseg): no equilibrium to compare";
    if (why.empty() && f.needs_equilibrium && !c.tracer.value("converged", false))
      why = !is_tumbler(f.kind) ? "the tracer had not converged (still migrating when the run ended): its h is no equilibrium"
                                   : fmt::format("R_t not converged ({} kept passages, 3 needed): run longer",
                                                 c.tracer.value("kept_passages", 0));
    if (why.empty() && f.extra) why = f.extra(c);
    if (!why.empty()) {
      s.left_out.push_back({{"name", r.name}, {"size_ratio", c.ratio}, {"reason", why}});
      continue;
    }
    s.used.push_back(c);
    s.of_record.push_back(r.origin());
  }
  if (s.used.empty()) {
    const std::string why =
        fmt::format("the record ({}) holds no {} run with {}", record_dir(), kind_words(f.kind), f.range_words);
    throw NotRun(why + left_out_words(s.details()) + " (file a finished paper-scale run with granseg record)", s.details());
  }
  return s;
}

// ---- what one run gives ------------------------------------------------------

struct Point {
  double value = NAN;
  double added = 0;                                  // statistical error (and allowances) added to the tolerance
  nlohmann::json about = nlohmann::json::object();   // how
};

// Standard error of R_t: R_t_std / sqrt(kept passages), passages taken as
// independent (one per circuit, through the flowing layer in between: about
// 0.6 of a turn apart in the records, so neighbours may be correlated and
// this error is, if anything, too small).
double rt_standard_error(const Candidate& c) {
  const double sd = num(c.tracer.value("R_t_std", nlohmann::json())), n = c.tracer.value("kept_passages", 0);
  return n >= 2 && std::isfinite(sd) ? sd / std::sqrt(n) : std::nan("");
}

// Batch-means standard error of h: the tracer's z after its transient, from
// the record's tracers.csv, in 10 consecutive batches. NaN when the record
// holds no trajectory (or fewer than 20 steady samples).
double h_standard_error(const Candidate& c) {
  const CsvData t = read_run_csv(*c.run, "tracers.csv");
  const int it = t.column("t"), iid = t.column("tracer"), iz = t.column("z");
  if (it < 0 || iz < 0) return std::nan("");
  const double from = num(c.tracer.value("transient_end_time", nlohmann::json()));
  const double id = num(c.tracer.value("id", nlohmann::json()));
  std::vector<double> z;
  for (const auto& row : t.rows)
    if (row[it] >= from && (iid < 0 || row[iid] == id)) z.push_back(row[iz]);
  constexpr int kBatches = 10;
  if (z.size() < 2 * kBatches) return std::nan("");
  const std::size_t per = z.size() / kBatches;
  std::vector<double> means;
  for (int b = 0; b < kBatches; ++b)
    means.push_back(std::accumulate(z.begin() + b * per, z.begin() + (b + 1) * per, 0.0) / double(per));
  const double m = std::accumulate(means.begin(), means.end(), 0.0) / kBatches;
  double ss = 0;
  for (double v : means) ss += (v - m) * (v - m);
  return std::sqrt(ss / (kBatches - 1) / kBatches);
}

// Twice the standard error, in the unit of the value (`scale` converts);
// 0 with a note when it cannot be estimated.
void add_two_se(Point& p, double se, double scale, const std::string& how) {
  if (std::isfinite(se)) {
    p.added += 2 * se * scale;
    p.about["standard_error"] = se * scale;
    p.about["standard_error_from"] = how;
  } else {
    p.about["standard_error"] = nullptr;
    p.about["standard_error_from"] = "not estimated (" + how + " unavailable): nothing added";
  }
}

// Compares every run with the reference; the measured value is the run
// furthest outside its tolerance (all of them in details["runs"]).
Measurement compare_each(const Reference& ref, const Selection& s, const std::function<Point(const Candidate&)>& eval,
                         const std::string& added_why) {
  const double expected = *ref.value;
  Measurement m;
  m.expected = expected;
  m.details = s.details();
  m.details["added_tolerance"] = added_why;
  nlohmann::json runs = nlohmann::json::array();
  double worst = -INFINITY;
  for (const Candidate& c : s.used) {
    const Point p = eval(c);
    const double allowed = ref.allowed_deviation(expected) + p.added;
    const double excess = std::isfinite(p.value) ? std::abs(p.value - expected) - allowed : INFINITY;
    nlohmann::json j = {{"name", c.run->name}, {"size_ratio", c.ratio}, {"tracer_diameter", c.tracer_d},
                        {"value", std::isfinite(p.value) ? nlohmann::json(p.value) : nlohmann::json(nullptr)},
                        {"added_tolerance", p.added}, {"within", excess <= 0}};
    j.update(p.about);
    runs.push_back(std::move(j));
    if (excess > worst) {
      worst = excess;
      m.measured = p.value;
      m.added_tolerance = p.added;
      m.details["worst_run"] = c.run->name;
    }
  }
  m.details["runs"] = runs;
  return m;
}

// The size ratio at which a value is largest, over the record's ratios
// (runs at the same ratio averaged). The record must bracket the reference's
// interval: a ratio below it, one in it and one above, else not-run.
Measurement argmax_ratio(const Reference& ref, const Selection& s, const std::function<Point(const Candidate&)>& eval) {
  const double lo = *ref.value - ref.allowed_deviation(*ref.value), hi = *ref.value + ref.allowed_deviation(*ref.value);
  std::map<double, std::vector<Point>> by_ratio;
  for (const Candidate& c : s.used) by_ratio[std::round(c.ratio * 1e6) / 1e6].push_back(eval(c));
  bool below = false, inside = false, above = false;
  for (const auto& [ratio, pts] : by_ratio) {
    below |= ratio < lo - 1e-9;
    above |= ratio > hi + 1e-9;
    inside |= ratio >= lo - 1e-9 && ratio <= hi + 1e-9;
  }
  nlohmann::json curve = nlohmann::json::array();
  double best = -INFINITY, best_ratio = NAN, best_se = 0;
  std::map<double, std::pair<double, double>> mean_se;
  for (const auto& [ratio, pts] : by_ratio) {
    double sum = 0, var = 0;
    for (const Point& p : pts) {
      sum += p.value;
      const double se = p.about.contains("standard_error") ? num(p.about["standard_error"]) : 0.0;
      var += std::isfinite(se) ? se * se : 0.0;
    }
    const double mean = sum / double(pts.size()), se = std::sqrt(var) / double(pts.size());
    mean_se[ratio] = {mean, se};
    curve.push_back({{"size_ratio", ratio}, {"value", mean}, {"standard_error", se}, {"runs", pts.size()}});
    if (mean > best) best = mean, best_ratio = ratio, best_se = se;
  }
  nlohmann::json details = s.details();
  details["curve"] = curve;
  if (!(below && inside && above))
    throw NotRun(fmt::format("the record's size ratios do not bracket [{:g}, {:g}] (it needs one below, one inside and "
                             "one above to place the maximum; it has {})",
                             lo, hi, curve.dump()),
                 details);
  // Near ties: ratios whose mean is within twice the combined standard error of the largest.
  nlohmann::json ties = nlohmann::json::array();
  for (const auto& [ratio, ms] : mean_se)
    if (ratio != best_ratio && best - ms.first <= 2 * std::hypot(best_se, ms.second)) ties.push_back(ratio);
  details["near_ties"] = ties;
  details["near_ties_rule"] =
      "ratios whose value is within twice the combined standard error of the largest: the maximum is the argmax of the "
      "means; a near tie is reported, not resolved";
  return Measurement{*ref.value, best_ratio, details};
}

// One point per size ratio of the thin-incline record (runs at the same ratio
// averaged): h, its fluctuation h_std, the measured free surface h_max.
struct InclinePoint {
  double ratio = NAN, h = NAN, h_std = NAN, h_max = NAN, tracer_d = NAN, d = NAN;
  int runs = 0;
};

std::vector<InclinePoint> incline_curve(const Selection& s) {
  std::map<double, InclinePoint> by_ratio;
  for (const Candidate& c : s.used) {
    InclinePoint& p = by_ratio[std::round(c.ratio * 1e6) / 1e6];
    const double h = num(c.tracer.value("h", nlohmann::json())), sd = num(c.tracer.value("h_std", nlohmann::json()));
    const double hmax = num(c.run->summary.value("h_max", nlohmann::json()));
    if (p.runs == 0) p = {c.ratio, 0, 0, 0, c.tracer_d, c.d, 0};
    p.h += h, p.h_std += sd, p.h_max += hmax, ++p.runs;
  }
  std::vector<InclinePoint> out;
  for (auto& [ratio, p] : by_ratio) {
    p.h /= p.runs, p.h_std /= p.runs, p.h_max /= p.runs;
    out.push_back(p);
  }
  return out;  // in increasing size ratio
}

// The size ratio of record that places a change of regime: `found` (a ratio
// of `pts`) with the nearest ratio of record on its other side `neighbour`;
// not-run unless they are within twice the tolerance of each other, so that
// one unit of resolution cannot pass for the paper's value.
Measurement placed_ratio(const Reference& ref, nlohmann::json details, double found, double neighbour,
                         const std::string& what) {
  const double resolution = 2 * ref.allowed_deviation(*ref.value);
  details["placed_between"] = {std::min(found, neighbour), std::max(found, neighbour)};
  if (!(std::abs(found - neighbour) <= resolution + 1e-9))
    throw NotRun(fmt::format("{} lies between d_t/d = {:g} and {:g} of the record: it needs a ratio in between, to place "
                             "it within {:g} (twice the tolerance){}; curve {}",
                             what, std::min(found, neighbour), std::max(found, neighbour), resolution,
                             left_out_words(details), details["curve"].dump()),
                 details);
  return Measurement{*ref.value, found, details};
}

// The transition from the surface to inside the flow: a tracer is inside when
// its centre is below the height at which it would touch the free surface,
// h_max - d_t/2, by more than its own fluctuation h_std (the rule the reference
// asks for). Measured: the smallest ratio inside above the largest ratio at the
// surface.
Measurement transition_ratio(const Reference& ref, const Selection& s) {
  nlohmann::json details = s.details(), curve = nlohmann::json::array();
  double surface = NAN;
  const std::vector<InclinePoint> pts = incline_curve(s);
  std::vector<bool> inside;
  for (const InclinePoint& p : pts) {
    inside.push_back(p.h < p.h_max - 0.5 * p.tracer_d - p.h_std);
    if (!inside.back()) surface = p.ratio;
    curve.push_back({{"size_ratio", p.ratio}, {"h", p.h}, {"h_std", p.h_std}, {"h_max", p.h_max},
                     {"touching_height", p.h_max - 0.5 * p.tracer_d}, {"inside", bool(inside.back())}});
  }
  details["curve"] = curve;
  details["inside_rule"] = "h < h_max - d_t/2 - h_std (h_max the run's measured free surface, h_std the fluctuation of h)";
  nlohmann::json out_of_order = nlohmann::json::array();
  double first_inside = NAN;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (inside[i] && pts[i].ratio < surface) out_of_order.push_back(pts[i].ratio);
    if (inside[i] && pts[i].ratio > surface && std::isnan(first_inside)) first_inside = pts[i].ratio;
  }
  details["inside_below_the_largest_at_the_surface"] = out_of_order;
  if (std::isnan(surface))
    throw NotRun("no ratio of record has its tracer at the surface" + left_out_words(details) + "; curve " + curve.dump(),
                 details);
  if (std::isnan(first_inside))
    throw NotRun(fmt::format("no ratio of record above {:g} (the largest at the surface) has its tracer inside the flow"
                             "{}; curve {}", surface, left_out_words(details), curve.dump()),
                 details);
  return placed_ratio(ref, details, first_inside, surface, "the transition from the surface to inside");
}

// The saturation of h near the bottom: the smallest ratio whose h is within
// one small bead (d) of the lowest h of record. It needs a larger ratio of
// record (else the lowest may still be falling).
Measurement saturation_ratio(const Reference& ref, const Selection& s) {
  nlohmann::json details = s.details(), curve = nlohmann::json::array();
  const std::vector<InclinePoint> pts = incline_curve(s);
  double lowest = INFINITY;
  for (const InclinePoint& p : pts) lowest = std::min(lowest, p.h);
  std::size_t first = pts.size();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool saturated = pts[i].h <= lowest + pts[i].d;
    if (saturated && first == pts.size()) first = i;
    curve.push_back({{"size_ratio", pts[i].ratio}, {"h", pts[i].h}, {"h_over_d", pts[i].h / pts[i].d},
                     {"saturated", saturated}});
  }
  details["curve"] = curve;
  details["saturated_rule"] = "h within one small-bead diameter d of the lowest h of record";
  if (first == pts.size()) throw NotRun("the record holds no converged thin-incline run", details);
  if (first + 1 == pts.size())
    throw NotRun(fmt::format("the first saturated ratio, {:g}, is the largest of record: a larger one must show that h "
                             "stays there{}; curve {}", pts[first].ratio, left_out_words(details), curve.dump()),
                 details);
  if (first == 0)
    throw NotRun(fmt::format("the smallest ratio of record, {:g}, is already saturated: a smaller one must show the "
                             "descent{}; curve {}", pts[first].ratio, left_out_words(details), curve.dump()),
                 details);
  return placed_ratio(ref, details, pts[first].ratio, pts[first - 1].ratio, "the saturation of h");
}

// Where the curve h crosses the line h_max - d_t/2, the tracer's top flush
// with the free surface (the paper's dashed line of Fig. planrough): between
// the largest ratio of record whose gap g = h - (h_max - d_t/2) is >= 0 and
// the next ratio of record, interpolated linearly in g; placed only when the
// two are within twice the tolerance of each other.
Measurement surface_line_crossing(const Reference& ref, const Selection& s) {
  nlohmann::json details = s.details(), curve = nlohmann::json::array();
  const std::vector<InclinePoint> pts = incline_curve(s);
  std::vector<double> gap;
  std::size_t last_above = pts.size();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    gap.push_back(pts[i].h - (pts[i].h_max - 0.5 * pts[i].tracer_d));
    if (gap.back() >= 0) last_above = i;
    curve.push_back({{"size_ratio", pts[i].ratio}, {"h", pts[i].h}, {"h_max", pts[i].h_max},
                     {"flush_height", pts[i].h_max - 0.5 * pts[i].tracer_d}, {"gap", gap.back()}});
  }
  details["curve"] = curve;
  details["gap_rule"] = "gap = h - (h_max - d_t/2), h_max the run's measured free surface: >= 0, the tracer's top at or "
                        "above the free surface";
  if (last_above == pts.size())
    throw NotRun("no ratio of record has its tracer's top at or above the free surface" + left_out_words(details) +
                     "; curve " + curve.dump(),
                 details);
  if (last_above + 1 == pts.size())
    throw NotRun(fmt::format("every ratio of record up to the largest, {:g}, has its tracer's top at or above the free "
                             "surface: a larger one must go below it{}; curve {}",
                             pts[last_above].ratio, left_out_words(details), curve.dump()),
                 details);
  const InclinePoint &a = pts[last_above], &b = pts[last_above + 1];
  const double ga = gap[last_above], gb = gap[last_above + 1];
  nlohmann::json measured = placed_ratio(ref, details, b.ratio, a.ratio, "the crossing of h with h_max - d_t/2").details;
  const double crossing = a.ratio + (b.ratio - a.ratio) * ga / (ga - gb);
  measured["interpolated_between"] = {a.ratio, b.ratio};
  return Measurement{*ref.value, crossing, measured};
}

// ---- the claims --------------------------------------------------------------

std::vector<RecordedRun> record() { return load_record(record_dir()); }

// R_t/R of a tumbler run, twice its standard error added.
Point rt_over_r(const Candidate& c) {
  Point p;
  const double R = num(c.run->summary.value("R", nlohmann::json()));
  p.value = num(c.tracer.value("R_t", nlohmann::json())) / R;
  add_two_se(p, rt_standard_error(c), 1.0 / R, "R_t_std / sqrt(kept passages)");
  p.about["R_t_std_over_R"] = num(c.tracer.value("R_t_std", nlohmann::json())) / R;
  p.about["kept_passages"] = c.tracer.value("kept_passages", 0);
  return p;
}

// As rt_over_r, and for a tracer of the other series the paper's own bound on
// the tracer-size effect (4 % of R_t: tumbler2d_tracer_size_effect_upto6mm).
std::function<Point(const Candidate&)> rt_over_r_series(double series_tracer) {
  return [series_tracer](const Candidate& c) {
    Point p = rt_over_r(c);
    if (!same(c.tracer_d, series_tracer, 1e-3)) {
      p.added += kSizeEffect * p.value;
      p.about["size_allowance"] = kSizeEffect * p.value;
      p.about["size_allowance_why"] = fmt::format(
          "a {:.4g} mm tracer against the paper's {:.4g} mm series: \"When the 2 different tracers have the same size "
          "ratio d_t/d, the resulting positions coincide\" and \"Up to a diameter of d_t=6 mm, R_t are almost "
          "identical\" (section \"Higher size ratios\"), read as within 4 % (tumbler2d_tracer_size_effect_upto6mm)",
          1e3 * c.tracer_d, 1e3 * series_tracer);
    }
    return p;
  };
}

// The revolutions a tumbler run's tracer took to converge: the turn of its
// first passage after the transient (the MSER cut of the R_ti series,
// observables/tumbler_analysis.hpp), from passages.csv. The transient ended
// between the last passage dropped and that one, so their gap in turns is
// added (from the start of the rotation when none was dropped).
Point revolutions_to_steady(const Candidate& c) {
  Point p;
  const CsvData t = read_run_csv(*c.run, "passages.csv");
  const int turns = t.column("turns"), kept = t.column("kept");
  double before = 0;
  for (const auto& row : t.rows) {
    if (row[kept] == 1) {
      p.value = row[turns];
      p.added = row[turns] - before;
      p.about["last_passage_dropped_at_turns"] = before;
      break;
    }
    before = row[turns];
  }
  p.about["passages"] = t.rows.size();
  return p;
}

// A run of the paper's 3 mm series ("" when it is one, else why not).
std::string three_mm_series(const Candidate& c) {
  return same(c.tracer_d, 0.003, 1e-3) ? std::string() : std::string("not the 3 mm series");
}
std::string four_85_mm_series(const Candidate& c) {
  return same(c.tracer_d, 0.00485, 1e-3) ? std::string() : std::string("not the 4.85 mm series");
}

// The paper's start (tumbler2d_revolutions_to_steady_dt16): a 3 mm tracer
// "first placed at random", with passages.csv giving each passage's turns
// and whether it is kept.
std::string random_start_with_passages(const Candidate& c) {
  if (std::string why = three_mm_series(c); !why.empty()) return why;
  if (c.run->scene("tumbler", "tracer_start") != "random") return "the tracer was not placed at random";
  const CsvData t = read_run_csv(*c.run, "passages.csv");
  if (t.column("turns") < 0 || t.column("kept") < 0) return "no passages.csv with turns and kept columns";
  return {};
}

// Where a tumbler run's tracer flows in the layer (observables/
// tumbler_analysis.hpp: its crossings of the layer's middle after its
// convergence, from the record's tracers.csv and the surface and thickness of
// summary.json), in small-bead diameters; the bottom gap's standard error
// from the crossings' spread. NaN gaps when the run has no crossing to count.
struct LayerGaps {
  double top = NAN, bottom = NAN, standard_error = NAN;
  std::size_t crossings = 0;
};
LayerGaps layer_gaps(const Candidate& c) {
  const nlohmann::json& js = c.run->summary;
  const CsvData tr = read_run_csv(*c.run, "tracers.csv");
  const int it = tr.column("t"), ix = tr.column("x"), iz = tr.column("z"), id = tr.column("tracer");
  LayerGaps g;
  if (it < 0 || ix < 0 || iz < 0) return g;
  std::vector<double> t, x, z;
  for (const auto& row : tr.rows)
    if (id < 0 || row[id] == num(c.tracer.value("id", nlohmann::json())))
      t.push_back(row[it]), x.push_back(row[ix]), z.push_back(row[iz]);
  const double thickness = num(js.value("flowing_layer_thickness", nlohmann::json()));
  const double omega = num(js.value("rpm", nlohmann::json()));  // its sign is the rotation's
  const auto crossings = flowing_layer_crossings(t, x, z, num(js.value("surface_height_at_axis", nlohmann::json())),
                                                 num(js.value("surface_angle_deg", nlohmann::json())), thickness, omega);
  const double from = num(c.tracer.value("convergence_time", nlohmann::json()));
  const LayerPlace p = layer_place(crossings, std::isfinite(from) ? from : 0.0, thickness, c.tracer_d);
  g.crossings = p.crossings;
  g.top = p.top_gap / c.d;
  g.bottom = p.bottom_gap / c.d;
  if (p.crossings >= 2) g.standard_error = p.depth_std / std::sqrt(double(p.crossings)) / c.d;
  return g;
}

// The reverse position's onset: the smallest ratio whose tracer flows
// touching the bottom of the layer (its bottom within half a small bead of
// it, twice the gap's standard error allowed), above the largest ratio whose
// tracer does not, judged on each run's crossings of the layer's middle.
Measurement reverse_onset_ratio(const Reference& ref, const Selection& s) {
  nlohmann::json details = s.details(), curve = nlohmann::json::array();
  std::vector<std::pair<double, bool>> pts;  // ratio, touching
  for (const Candidate& c : s.used) {
    const LayerGaps g = layer_gaps(c);
    if (g.crossings == 0) continue;
    const double se = std::isfinite(g.standard_error) ? g.standard_error : 0.0;
    const bool touching = g.bottom <= 0.5 + 2 * se;
    pts.push_back({c.ratio, touching});
    curve.push_back({{"name", c.run->name}, {"size_ratio", c.ratio}, {"crossings", g.crossings},
                     {"top_gap_d", g.top}, {"bottom_gap_d", g.bottom}, {"bottom_gap_standard_error_d", se},
                     {"touching_bottom", touching}});
  }
  std::sort(pts.begin(), pts.end());
  details["curve"] = curve;
  details["touching_rule"] = "bottom gap (thickness - depth - d_t/2)/d <= 0.5 + 2 standard errors, the depth the mean over "
                             "the tracer's crossings of the layer's middle after its convergence";
  double clear = NAN, onset = NAN;
  for (const auto& [ratio, touching] : pts)
    if (!touching) clear = ratio;
  for (const auto& [ratio, touching] : pts)
    if (touching && ratio > clear && std::isnan(onset)) onset = ratio;
  if (std::isnan(clear))
    throw NotRun("no ratio of record has its tracer clear of the layer's bottom" + left_out_words(details) + "; curve " +
                     curve.dump(),
                 details);
  if (std::isnan(onset))
    throw NotRun(fmt::format("no ratio of record above {:g} (the largest clear of the bottom) has its tracer touching "
                             "the layer's bottom{}; curve {}",
                             clear, left_out_words(details), curve.dump()),
                 details);
  return placed_ratio(ref, details, onset, clear, "the onset of the reverse position");
}

// The flowing layer's thickness in small-bead diameters: the velocity map's
// depth where the velocity along the surface reverses, at the surface's
// middle (observables/tumbler_analysis.hpp).
Point flow_thickness_in_d(const Candidate& c) {
  Point p;
  const nlohmann::json& js = c.run->summary;
  p.value = num(js.value("flowing_layer_thickness_d", nlohmann::json()));
  p.about["flowing_layer_thickness"] = js.value("flowing_layer_thickness", nlohmann::json());
  return p;
}
const std::string kOneMapPerRun =
    "nothing: one velocity map per run (its depth where the velocity along the surface reverses, at the surface's "
    "middle)";

// A run whose tracer crosses the layer's middle after its convergence ("" when
// it does, else why not): its place in the layer is measured on those crossings.
std::string crosses_the_layer(const Candidate& c) {
  return layer_gaps(c).crossings > 0 ? std::string() : "its tracer never crosses the layer's middle after its convergence";
}

const std::string kTwoSeTumbler =
    "twice the standard error of R_t/R (R_t_std / sqrt(kept passages) / R), plus for a tracer of the other series "
    "the paper's 4 % bound on the tracer-size effect";

// Pairs of 2D tumbler runs of `s` at the same d_t/d, one with a tracer
// `is_reference` accepts and one with a tracer `is_other` accepts:
// |R_t(other) - R_t(reference)| / R_t(reference), twice the two R_t's
// combined standard error (over R_t(reference)) added to the tolerance; the
// pair furthest outside its tolerance is the measurement.
Measurement tracer_size_effect(const Reference& ref, const Selection& s, const std::function<bool(double)>& is_reference,
                               const std::function<bool(double)>& is_other, const std::string& which) {
  Selection pairs;
  pairs.record = s.record;
  pairs.left_out = s.left_out;
  Measurement m;
  m.expected = *ref.value;
  m.measured = NAN;
  nlohmann::json list = nlohmann::json::array();
  double worst = -INFINITY;
  for (const Candidate& a : s.used) {
    if (!is_reference(a.tracer_d)) continue;
    for (const Candidate& b : s.used) {
      if (&a == &b || !is_other(b.tracer_d) || !same(a.ratio, b.ratio, 1e-4)) continue;
      const Point pa = rt_over_r(a), pb = rt_over_r(b);
      const double v = std::abs(pb.value - pa.value) / pa.value;
      const double sa = num(pa.about["standard_error"]), sb = num(pb.about["standard_error"]);
      const double added = std::isfinite(sa) && std::isfinite(sb) ? 2 * std::hypot(sa, sb) / pa.value : 0.0;
      list.push_back({{"size_ratio", a.ratio}, {"run_reference", a.run->name}, {"run_other", b.run->name},
                      {"reference_tracer_diameter", a.tracer_d}, {"other_tracer_diameter", b.tracer_d},
                      {"relative_difference", v}, {"added_tolerance", added}});
      pairs.of_record.push_back(a.run->origin());
      pairs.of_record.push_back(b.run->origin());
      const double excess = std::abs(v - m.expected) - ref.allowed_deviation(m.expected) - added;
      if (excess > worst) worst = excess, m.measured = v, m.added_tolerance = added;
    }
  }
  if (list.empty())
    throw NotRun(fmt::format("the record ({}) holds no pair of converged 2D tumbler runs at the same d_t/d with {}",
                             record_dir(), which),
                 s.details());
  m.details = pairs.details();
  m.details["pairs"] = list;
  m.details["added_tolerance"] = "twice the combined standard error of the two R_t, over the reference tracer's R_t";
  return m;
}

void add_tumbler2d(std::vector<Claim>& out) {
  out.push_back({"tumbler2d-periphery-small-ratios",
                 "2D tumbler of record, d_t/d 1.2 to 3: the tracer is at the periphery, gap (R - d_t/2 - R_t)/d "
                 "within half a small disk",
                 "tumbler2d_periphery_small_ratios", "tumbler_rt", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler2d, 1.2, 3.0, "d_t/d from 1.2 to 3"});
                   return compare_each(ref, s, [](const Candidate& c) {
                     Point p;
                     const double R = num(c.run->summary.value("R", nlohmann::json()));
                     const double rt = num(c.tracer.value("R_t", nlohmann::json()));
                     p.value = (R - 0.5 * c.tracer_d - rt) / c.d;
                     p.about["R_t_over_R"] = rt / R;
                     p.about["periphery_over_R"] = (R - 0.5 * c.tracer_d) / R;
                     add_two_se(p, rt_standard_error(c), 1.0 / c.d, "R_t_std / sqrt(kept passages)");
                     return p;
                   }, "twice the standard error of R_t (R_t_std / sqrt(kept passages)), in d");
                 }});
  out.push_back({"tumbler2d-rt-asymptote",
                 "2D tumbler of record, d_t/d 16 to 33 (the 3 mm series' largest ratios): R_t/R close to the paper's "
                 "asymptote 0.55",
                 "tumbler2d_rt_over_r_asymptote_3mm", "tumbler_rt", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler2d, 16.0, 33.4, "d_t/d from 16 to 33"});
                   return compare_each(ref, s, rt_over_r_series(0.003), kTwoSeTumbler);
                 }});
  out.push_back({"tumbler2d-rt-largest",
                 "2D tumbler of record, d_t/d above 33 (the 4.85 mm series beyond the 3 mm one, up to 60): R_t/R "
                 "remains close to 0.5",
                 "tumbler2d_rt_over_r_largest", "tumbler_rt", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler2d, 33.5, 1e9, "d_t/d above 33"});
                   return compare_each(ref, s, rt_over_r_series(0.00485), kTwoSeTumbler);
                 }});
  out.push_back({"tumbler2d-max-ratio",
                 "2D tumbler of record, 3 mm tracer: R_t/R is largest at d_t/d = 2.5",
                 "tumbler2d_max_ratio_3mm", "tumbler_rt", [](const Reference& ref) {
                   const Selection s =
                       select_runs({Kind::tumbler2d, 0, 1e9, "the 3 mm tracer", kMaxTracer, three_mm_series});
                   return argmax_ratio(ref, s, rt_over_r);
                 }});
  out.push_back({"tumbler2d-revolutions-to-steady",
                 "2D tumbler of record, 3 mm tracer at d_t/d = 16 placed at random: the revolutions until R_ti has "
                 "converged (its first passage after the transient), 4 to 5",
                 "tumbler2d_revolutions_to_steady_dt16", "", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler2d, 16, 16, "d_t/d = 16, a 3 mm tracer placed at "
                                                    "random", kMaxTracer, random_start_with_passages});
                   return compare_each(ref, s, revolutions_to_steady,
                                       "the turns between the last passage dropped as transient and the first kept");
                 }});
  out.push_back({"tumbler-flow-thickness-dt2",
                 "tumbler of record at d_t/d = 2 with the 3 mm tracer (d = 1.5 mm; the record's are 2D, whose "
                 "thickness the paper finds nearly that of 3D): flowing layer about 8 d thick at the middle",
                 "tumbler3d_flow_thickness_dt2", "", [](const Reference& ref) {
                   const Selection s =
                       select_runs({Kind::tumbler2d, 2, 2, "d_t/d = 2 and the 3 mm tracer", kMaxTracer, three_mm_series});
                   return compare_each(ref, s, flow_thickness_in_d, kOneMapPerRun);
                 }});
  out.push_back({"tumbler-flow-thickness-dt25",
                 "tumbler of record at d_t/d = 25 with the 4.85 mm tracer (d = 0.194 mm, within 1 % of the 3D "
                 "series' 0.192 mm with its 4.8 mm tracer; the record's are 2D, whose thickness the paper finds "
                 "nearly that of 3D for a given small bead size): flowing layer about 34 d thick at the middle",
                 "tumbler3d_flow_thickness_dt25", "", [](const Reference& ref) {
                   const Selection s = select_runs(
                       {Kind::tumbler2d, 25, 25, "d_t/d = 25 and the 4.85 mm tracer", kMaxTracer, four_85_mm_series});
                   return compare_each(ref, s, flow_thickness_in_d, kOneMapPerRun);
                 }});
  out.push_back({"tumbler2d-dt20-flow-thickness",
                 "2D tumbler of record at d_t/d = 20 (either tracer series: the paper does not name it): flowing "
                 "layer about 25 d thick at the middle",
                 "tumbler2d_dt20_flow_thickness", "", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler2d, 20, 20, "d_t/d = 20"});
                   return compare_each(ref, s, flow_thickness_in_d, kOneMapPerRun);
                 }});
  out.push_back({"tumbler2d-dt20-beads-below",
                 "2D tumbler of record at d_t/d = 20 (either tracer series): about 6 small disks between the "
                 "tracer's bottom and the flowing layer's, (thickness - depth - d_t/2)/d as it crosses the middle",
                 "tumbler2d_dt20_beads_below", "", [](const Reference& ref) {
                   const Selection s =
                       select_runs({Kind::tumbler2d, 20, 20, "d_t/d = 20", kMaxTracer, crosses_the_layer});
                   return compare_each(ref, s, [](const Candidate& c) {
                     const LayerGaps g = layer_gaps(c);
                     Point p;
                     p.value = g.bottom;
                     p.about["crossings"] = g.crossings;
                     p.about["top_gap_d"] = g.top;
                     add_two_se(p, g.standard_error, 1.0, "the bottom gap's spread over the crossings / sqrt(crossings)");
                     return p;
                   }, "twice the standard error of the bottom gap over the tracer's crossings of the middle, in d");
                 }});
  out.push_back({"tumbler2d-reverse-onset-ratio",
                 "2D tumbler of record: the smallest d_t/d whose tracer flows touching the bottom of the flowing "
                 "layer (above those clear of it) lies in (20, 40]",
                 "tumbler2d_reverse_onset_ratio", "", [](const Reference& ref) {
                   return reverse_onset_ratio(ref, select_runs({Kind::tumbler2d, 0, 1e9, "any size ratio"}));
                 }});
  out.push_back({"tumbler2d-tracer-size-effect",
                 "2D tumbler of record, the same d_t/d with the 3 mm and another tracer up to 6 mm: R_t within 4 %",
                 "tumbler2d_tracer_size_effect_upto6mm", "", [](const Reference& ref) {
                   return tracer_size_effect(
                       ref, select_runs({Kind::tumbler2d, 0, 1e9, "any size ratio"}),
                       [](double d) { return same(d, 0.003, 1e-3); }, [](double d) { return !same(d, 0.003, 1e-3); },
                       "the 3 mm and another tracer up to 6 mm");
                 }});
  out.push_back({"tumbler2d-tracer-size-effect-9p7mm",
                 "2D tumbler of record, d_t/d = 25 or 40 with the 9.7 mm tracer (D = 5 d_t) and a tracer up to 6 mm: "
                 "R_t differs by about 4 %",
                 "tumbler2d_tracer_size_effect_9p7mm", "", [](const Reference& ref) {
                   Filter f{Kind::tumbler2d, 25, 40, "d_t/d = 25 or 40"};
                   f.max_tracer = 0.0097;
                   f.extra = [](const Candidate& c) {
                     return same(c.ratio, 25, 1e-4) || same(c.ratio, 40, 1e-4)
                                ? std::string()
                                : std::string("d_t/d neither 25 nor 40 (the paper's comparison)");
                   };
                   return tracer_size_effect(
                       ref, select_runs(f), [](double d) { return d <= kMaxTracer * (1 + 1e-6); },
                       [](double d) { return same(d, 0.0097, 1e-3); }, "a tracer up to 6 mm and the 9.7 mm one");
                 }});
}

void add_tumbler3d(std::vector<Claim>& out) {
  out.push_back({"tumbler3d-rt-asymptote-exp",
                 "3D tumbler of record, d_t/d >= 20 (reverse, \"asymptotic\" positions): R_t/R against the 3D "
                 "experiments' asymptote 0.35, which the paper's 3D simulations match",
                 "tumbler3d_exp_rt_over_r_asymptote", "tumbler_rt", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler3d, 20.0, 1e9, "d_t/d >= 20"});
                   return compare_each(ref, s, rt_over_r,
                                       "twice the standard error of R_t/R (R_t_std / sqrt(kept passages) / R); the "
                                       "experiment's own scatter is not printed and is not added");
                 }});
  out.push_back({"tumbler3d-max-ratio", "3D tumbler of record: R_t/R is largest at d_t/d between 1.5 and 2",
                 "tumbler3d_max_ratio", "tumbler_rt", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::tumbler3d, 0, 1e9, "any size ratio"});
                   return argmax_ratio(ref, s, rt_over_r);
                 }});
}

// ---- axial-length independence of the 3D drum (issue 3) ----------------------

// The scene keys two runs share, apart from the axial length and the run's
// own settings (duration, threads, sampling); "" when they agree, else the
// first key that differs. A key only one of them has postdates the other's
// granseg (it had the default): not compared.
std::string differs_beyond_axial_length(const RecordedRun& a, const RecordedRun& b) {
  const nlohmann::json &sa = a.summary["scene"], &sb = b.summary["scene"];
  for (const auto& [table, entries] : sa.items()) {
    if (table == "run" || !entries.is_object() || !sb.contains(table)) continue;
    for (const auto& [key, value] : entries.items()) {
      if (table == "tumbler" && key == "axial_length") continue;
      if (!sb[table].contains(key)) continue;
      const nlohmann::json& other = sb[table][key];
      const bool equal = value.is_number() && other.is_number() ? same(num(value), num(other), 1e-9) : value == other;
      if (!equal) return fmt::format("{}.{}: {} against {}", table, key, value.dump(), other.dump());
    }
  }
  return "";
}

// Pairs of converged 3D tumbler runs of record that differ only in
// tumbler.axial_length; the measured value is the largest |difference| of
// `quantity` over the pairs, with twice the combined standard error added
// where `se` gives one.
Measurement axial_length_pairs(const Reference& ref, const std::string& what,
                               const std::function<double(const RecordedRun&)>& quantity,
                               const std::function<double(const RecordedRun&)>& se) {
  const auto rec = record();
  std::vector<const RecordedRun*> runs;
  nlohmann::json left_out = nlohmann::json::array(), of_record = nlohmann::json::array();
  for (const RecordedRun& r : rec) {
    if (!is_kind(r, Kind::tumbler3d)) continue;
    const nlohmann::json t = r.tracer();
    if (!t.is_object() || !t.value("converged", false)) {
      left_out.push_back({{"name", r.name}, {"reason", "no converged tracer"}});
      continue;
    }
    runs.push_back(&r);
  }
  Measurement m;
  m.expected = 0.0;  // a difference between two runs; a target reference carries no value
  m.measured = NAN;
  nlohmann::json pairs = nlohmann::json::array();
  double worst = -INFINITY;
  bool added_any = false;
  for (std::size_t a = 0; a < runs.size(); ++a)
    for (std::size_t b = a + 1; b < runs.size(); ++b) {
      const double la = num(runs[a]->scene("tumbler", "axial_length")), lb = num(runs[b]->scene("tumbler", "axial_length"));
      if (same(la, lb) || !differs_beyond_axial_length(*runs[a], *runs[b]).empty()) continue;
      const double qa = quantity(*runs[a]), qb = quantity(*runs[b]);
      const double ea = se(*runs[a]), eb = se(*runs[b]);
      const double added = std::isfinite(ea) && std::isfinite(eb) ? 2 * std::hypot(ea, eb) : 0.0;
      added_any |= added > 0;
      const double v = std::abs(qa - qb);
      pairs.push_back({{"runs", {runs[a]->name, runs[b]->name}}, {"axial_length_d", {la, lb}}, {what, {qa, qb}},
                       {"difference", v}, {"added_tolerance", added}});
      of_record.push_back(runs[a]->origin());
      of_record.push_back(runs[b]->origin());
      const double excess = v - ref.allowed_deviation(m.expected) - added;
      if (excess > worst) worst = excess, m.measured = v, m.added_tolerance = added;
    }
  const nlohmann::json details = {{"record", record_dir()}, {"of_record", of_record}, {"left_out", left_out},
                                  {"pairs", pairs}};
  if (pairs.empty())
    throw NotRun(fmt::format("the record ({}) holds no two converged 3D tumbler runs that differ only in "
                             "tumbler.axial_length (file one run at two lengths with granseg record)",
                             record_dir()),
                 details);
  m.details = details;
  m.details["added_tolerance"] = added_any ? "twice the combined standard error of the two runs"
                                          : "none (no standard error for this quantity)";
  return m;
}

void add_tumbler3d_axial(std::vector<Claim>& out) {
  out.push_back({"tumbler3d-axial-length-rt",
                 "3D tumbler of record, the same drum at two periodic axial lengths: R_t/R does not depend on it",
                 "tumbler3d_axial_length_rt", "", [](const Reference& ref) {
                   return axial_length_pairs(
                       ref, "R_t_over_R",
                       [](const RecordedRun& r) { return num(r.tracer().value("R_t", nlohmann::json())) / num(r.summary.value("R", nlohmann::json())); },
                       [](const RecordedRun& r) {
                         const nlohmann::json t = r.tracer();
                         const double n = t.value("kept_passages", 0);
                         return num(t.value("R_t_std", nlohmann::json())) / std::sqrt(n) / num(r.summary.value("R", nlohmann::json()));
                       });
                 }});
  out.push_back({"tumbler3d-axial-length-flow",
                 "3D tumbler of record, the same drum at two periodic axial lengths: the flowing-layer thickness "
                 "(in d) does not depend on it",
                 "tumbler3d_axial_length_flow", "", [](const Reference& ref) {
                   return axial_length_pairs(
                       ref, "flowing_layer_thickness_d",
                       [](const RecordedRun& r) { return num(r.summary.value("flowing_layer_thickness_d", nlohmann::json())); },
                       [](const RecordedRun&) { return std::nan(""); });
                 }});
}

// h of an incline run [m], twice its batch-means standard error added.
Point incline_h(const Candidate& c) {
  Point p;
  p.value = num(c.tracer.value("h", nlohmann::json()));
  add_two_se(p, h_standard_error(c), 1.0, "batch means of the record's tracers.csv after the transient");
  p.about["h_std"] = c.tracer.value("h_std", nlohmann::json());
  p.about["h_max"] = c.run->summary.value("h_max", nlohmann::json());
  p.about["domain_d"] = num(c.run->scene("incline", "length"));
  return p;
}

std::function<Point(const Candidate&)> scaled(std::function<Point(const Candidate&)> f,
                                               std::function<double(const Candidate&)> scale) {
  return [f, scale](const Candidate& c) {
    Point p = f(c);
    const double k = scale(c);
    p.value *= k;
    p.added *= k;
    if (p.about.contains("standard_error") && p.about["standard_error"].is_number())
      p.about["standard_error"] = p.about["standard_error"].get<double>() * k;
    return p;
  };
}

// Small beads between an incline's tracer and the sticky plane z = 0 (the
// origin of h), as the paper counts them: the gap h - d_t/2 in small-bead
// diameters d (its own figures, "r_t = 0.024 m ... about 4 small beads
// remain" at h = 0.05 m, make 4.3 d), not in layers of the packing.
Point beads_below(const Candidate& c) {
  Point p = scaled(incline_h, [](const Candidate& k) { return 1.0 / k.d; })(c);
  p.about["h_over_d"] = p.value;
  p.value -= 0.5 * c.tracer_d / c.d;
  return p;
}

const std::string kTwoSeIncline =
    "twice the batch-means standard error of h (10 batches of the tracer's z after its transient, from the record's "
    "tracers.csv; nothing added when the record has no trajectory)";

std::string released_at_surface(const Candidate& c) {
  const auto release = c.run->scene("tracers", "release");
  return release == "surface" ? "" : "released at " + release.dump() + ": the paper's sinking tracer starts at the surface";
}

// The thin-incline runs of record at one size ratio with the tracer released
// at the surface: the sinking-velocity and settling-distance claims.
Selection surface_release_runs(int ratio) {
  return select_runs({Kind::nath3d, double(ratio), double(ratio),
                      fmt::format("d_t/d = {}, released at the surface", ratio), kMaxTracer, released_at_surface});
}

void add_nath3d(std::vector<Claim>& out) {
  out.push_back({"nath3d-max-ratio", "thin 3D incline of record (nath3d): h is largest at d_t/d between 1.5 and 1.8",
                 "incline3d_max_ratio", "nath3d", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::nath3d, 0, 1e9, "any size ratio"});
                   return argmax_ratio(ref, s, incline_h);
                 }});
  out.push_back({"nath3d-transition-ratio",
                 "thin 3D incline of record (nath3d): the smallest d_t/d whose tracer is inside the flow (centre "
                 "below h_max - d_t/2 by more than h_std) above those at the surface is 4",
                 "incline3d_thin_transition_start_ratio", "nath3d", [](const Reference& ref) {
                   return transition_ratio(ref, select_runs({Kind::nath3d, 0, 1e9, "any size ratio"}));
                 }});
  out.push_back({"nath3d-saturation-ratio",
                 "thin 3D incline of record (nath3d): the smallest d_t/d whose h is within one small bead of the "
                 "lowest h (saturation near the bottom) is 6",
                 "incline3d_thin_saturation_ratio", "nath3d", [](const Reference& ref) {
                   return saturation_ratio(ref, select_runs({Kind::nath3d, 0, 1e9, "any size ratio"}));
                 }});
  out.push_back({"nath3d-asymptote",
                 "thin 3D incline of record, d_t/d above 6: h/h_max (h from the sticky plane z = 0, h_max the "
                 "measured free surface) close to 1/2",
                 "incline3d_thin_asymptote_h_over_hmax", "nath3d", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::nath3d, 6.001, 1e9, "d_t/d above 6"});
                   return compare_each(ref, s, scaled(incline_h, [](const Candidate& c) {
                                         return 1.0 / num(c.run->summary.value("h_max", nlohmann::json()));
                                       }),
                                       kTwoSeIncline + ", over h_max");
                 }});
  out.push_back({"nath3d-dt8-h",
                 "thin 3D incline of record, d_t/d = 8: h (from the sticky plane z = 0) close to 0.05 m",
                 "incline3d_dt8_h", "nath3d", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::nath3d, 8.0, 8.0, "d_t/d = 8"});
                   return compare_each(ref, s, incline_h, kTwoSeIncline);
                 }});
  out.push_back({"nath3d-reverse-depth-range",
                 "thin 3D incline of record, d_t/d 5 to 12: h (from z = 0) between 9 and 10.2 d",
                 "incline3d_reverse_depth_range", "nath3d", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::nath3d, 5.0, 12.0, "d_t/d from 5 to 12"});
                   return compare_each(ref, s, scaled(incline_h, [](const Candidate& c) { return 1.0 / c.d; }),
                                       kTwoSeIncline + ", in d");
                 }});
  out.push_back({"nath3d-dt8-beads-below",
                 "thin 3D incline of record, d_t/d = 8: about 4 small beads between the tracer and the plane z = 0, "
                 "(h - d_t/2)/d",
                 "incline3d_dt8_beads_below", "", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::nath3d, 8.0, 8.0, "d_t/d = 8"});
                   return compare_each(ref, s, beads_below, kTwoSeIncline + ", in d");
                 }});
  out.push_back({"nath3d-largest-beads-below",
                 "thin 3D incline of record, d_t/d = 10 and 12: about 4 small beads below the tracer, (h - d_t/2)/d",
                 "incline3d_thin_beads_below_largest", "", [](const Reference& ref) {
                   const Selection s = select_runs({Kind::nath3d, 10.0, 12.0, "d_t/d = 10 and 12"});
                   return compare_each(ref, s, beads_below, kTwoSeIncline + ", in d");
                 }});
  out.push_back({"nath3d-base-compacity",
                 "thin 3D incline of record: the rough base (beads frozen on the sticky plane) covers about 0.57 of "
                 "the plane (areal compacity, sum of pi r^2 over the area)",
                 "incline3d_base_compacity", "", [](const Reference& ref) {
                   Filter f{Kind::nath3d, 0, 1e9, "any size ratio"};
                   f.needs_equilibrium = false;
                   return compare_each(ref, select_runs(f), [](const Candidate& c) {
                     Point p;
                     p.value = num(c.run->summary.value("base_areal_compacity", nlohmann::json()));
                     p.about["seed"] = c.run->scene("run", "seed");
                     return p;
                   }, "nothing: one base per run (runs of one seed and scene share it); the runs listed show the "
                      "spread between bases");
                 }});
  for (int ratio : {8, 12}) {
    out.push_back({fmt::format("nath3d-vsink-dt{}", ratio),
                   fmt::format("thin 3D incline of record, d_t/d = {}, released at the surface: constant sinking "
                               "velocity (slope of z(t) between the 10 % and 90 % passages)", ratio),
                   fmt::format("incline3d_vsink_dt{}", ratio), "", [ratio](const Reference& ref) {
                     const Selection s = surface_release_runs(ratio);
                     return compare_each(ref, s, [](const Candidate& c) {
                       Point p;
                       p.value = num(c.tracer.value("v_sink", nlohmann::json()));
                       add_two_se(p, num(c.tracer.value("v_sink_stderr", nlohmann::json())), 1.0,
                                  "the least-squares slope's standard error (v_sink_stderr)");
                       return p;
                     }, "twice the least-squares standard error of the slope (v_sink_stderr in summary.json)");
                   }});
  }
  for (int ratio : {8, 12}) {
    out.push_back({fmt::format("nath3d-settling-distance-dt{}", ratio),
                   fmt::format("thin 3D incline of record, d_t/d = {}, released at the surface: horizontal distance "
                               "travelled until the 90 % passage to h, in d", ratio),
                   fmt::format("incline3d_settle_dist_dt{}_thin", ratio), "", [ratio](const Reference& ref) {
                     const Selection s = surface_release_runs(ratio);
                     return compare_each(ref, s, [](const Candidate& c) {
                       Point p;
                       p.value = num(c.tracer.value("settling_distance_d", nlohmann::json()));
                       p.about["settling_time"] = c.tracer.value("settling_time", nlohmann::json());
                       return p;
                     }, "nothing: one run, no run-to-run spread; the paper judges \"stationary\" by eye, we take the "
                        "90 % passage (README, settling_distance_d)");
                   }});
  }
}

// The 2D incline claims, one set for each of the paper's three flow
// thicknesses (its statements cover all three); a thickness with no run of
// record leaves its claims not-run.
std::string hmax_label(double hmax) { return fmt::format("h{:03.0f}", 100 * hmax); }  // 0.12 m: "h012"

Filter incline2d_filter(double hmax, double lo, double hi, const std::string& ratios) {
  Filter f{Kind::incline2d, lo, hi, fmt::format("h_max = {:g} m and {}", hmax, ratios)};
  f.hmax = hmax;
  return f;
}

void add_incline2d(std::vector<Claim>& out) {
  for (double hmax : kIncline2dHmax) {
    const std::string id = "incline2d-" + hmax_label(hmax), of = fmt::format("2D incline of record, h_max = {:g} m", hmax);
    out.push_back({id + "-max-ratio", of + ": h is largest at d_t/d between 2 and 3", "incline2d_max_ratio",
                   "incline2d", [hmax](const Reference& ref) {
                     return argmax_ratio(ref, select_runs(incline2d_filter(hmax, 0, 1e9, "any size ratio")), incline_h);
                   }});
    out.push_back({id + "-transition-ratio",
                   of + ": the smallest d_t/d whose tracer is inside the flow (centre below h_max - d_t/2 by more "
                        "than h_std) above those at the surface is between 5 and 7",
                   "incline2d_transition_start_ratio", "incline2d", [hmax](const Reference& ref) {
                     return transition_ratio(ref, select_runs(incline2d_filter(hmax, 0, 1e9, "any size ratio")));
                   }});
    out.push_back({id + "-saturation-ratio",
                   of + ": the smallest d_t/d whose h is within one small disk of the lowest h is between 10 and 15",
                   "incline2d_saturation_ratio", "incline2d", [hmax](const Reference& ref) {
                     return saturation_ratio(ref, select_runs(incline2d_filter(hmax, 0, 1e9, "any size ratio")));
                   }});
    // "Very large size ratios": from 10, where the paper's 2D saturation ("d_t/d = 10 or 15") begins.
    out.push_back({id + "-asymptote",
                   of + ", d_t/d from 10: h/h_max (h from the sticky plane z = 0, h_max the measured free surface) "
                        "close to 1/2",
                   "incline2d_asymptote_h_over_hmax", "incline2d", [hmax](const Reference& ref) {
                     const Selection s = select_runs(incline2d_filter(hmax, 10, 1e9, "d_t/d from 10"));
                     return compare_each(ref, s, scaled(incline_h, [](const Candidate& c) {
                                           return 1.0 / num(c.run->summary.value("h_max", nlohmann::json()));
                                         }),
                                         kTwoSeIncline + ", over h_max");
                   }});
  }
  const double thin = kIncline2dHmax.front();
  out.push_back({"incline2d-" + hmax_label(thin) + "-surface-limit-ratio",
                 "2D incline of record, h_max = 0.12 m: h crosses h_max - d_t/2 (the tracer's top flush with the free "
                 "surface) at d_t/d around 5",
                 "incline2d_thin_surface_limit_ratio", "incline2d", [thin](const Reference& ref) {
                   return surface_line_crossing(ref, select_runs(incline2d_filter(thin, 0, 1e9, "any size ratio")));
                 }});
}

// ---- figures -----------------------------------------------------------------

// Rows: series, size_ratio, value, std, x_lo, x_hi, y_lo, y_hi. Points (the
// record's runs) have no box; reference rows are boxes (value +- tolerance,
// over the ratios the statement covers) with their centre as the point.
std::vector<std::string> figure_columns() { return {"series", "size_ratio", "value", "std", "x_lo", "x_hi", "y_lo", "y_hi"}; }

std::vector<double> point_row(double series, double x, double y, double sd) { return {series, x, y, sd, NAN, NAN, NAN, NAN}; }
std::vector<double> box_row(double series, double x_lo, double x_hi, double y_lo, double y_hi) {
  return {series, 0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi), NAN, x_lo, x_hi, y_lo, y_hi};
}

// The reference's interval [value - tol, value + tol] (nullopt when absent).
std::optional<std::pair<double, double>> interval(const ReferenceSet& refs, const std::string& id) {
  auto it = refs.find(id);
  if (it == refs.end() || !it->second.value) return std::nullopt;
  const double v = *it->second.value, t = it->second.allowed_deviation(v);
  return std::pair{v - t, v + t};
}

ReferenceSet references_of(const TierResult& r) {
  try {
    return load_reference_folder(r.reference_path);
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<RecordedRun> record_or_empty(std::string& problem) {
  try {
    return record();
  } catch (const std::exception& e) {
    problem = e.what();
    return {};
  }
}

// Series of the tumbler figure: 1 2D with the 3 mm tracer, 2 2D with another
// tracer (4.85 mm), 3 3D, 4 not converged (any); 11.. the paper's values.
Table tumbler_table(const TierResult& r) {
  Table t;
  t.columns = figure_columns();
  std::string problem;
  for (const RecordedRun& run : record_or_empty(problem)) {
    const bool two = is_kind(run, Kind::tumbler2d), three = is_kind(run, Kind::tumbler3d);
    if ((!two && !three) || !scene_mismatch(run, two ? Kind::tumbler2d : Kind::tumbler3d).empty()) continue;
    const nlohmann::json tr = run.tracer();
    if (!tr.is_object()) continue;
    const double R = num(run.summary.value("R", nlohmann::json()));
    const double dt = num(tr["diameter"]);
    const double series = !tr.value("converged", false) ? 4
                          : three                         ? 3
                          : same(dt, 0.003, 1e-3)         ? 1
                          : dt <= kMaxTracer * (1 + 1e-6) ? 2
                                                          : 5;
    t.rows.push_back(point_row(series, num(tr["size_ratio"]), num(tr.value("R_t", nlohmann::json())) / R,
                               num(tr.value("R_t_std", nlohmann::json())) / R));
  }
  const ReferenceSet refs = references_of(r);
  const double R = kDrumD / 2;
  if (auto y = interval(refs, "tumbler2d_rt_over_r_asymptote_3mm")) t.rows.push_back(box_row(11, 16, 33.3, y->first, y->second));
  if (auto y = interval(refs, "tumbler2d_rt_over_r_largest")) t.rows.push_back(box_row(12, 33.3, 60, y->first, y->second));
  if (auto x = interval(refs, "tumbler2d_max_ratio_3mm")) t.rows.push_back(box_row(13, x->first, x->second, 0, 1));
  if (auto g = interval(refs, "tumbler2d_periphery_small_ratios")) {
    // 3 mm tracer: periphery (R - d_t/2)/R, the gap's band in d at the ratio's ends (d = 2.5 mm at 1.2, 1 mm at 3).
    const double dt = 0.003, top = (R - dt / 2) / R;
    t.rows.push_back(box_row(14, 1.2, 3.0, top - g->second * (dt / 1.2) / R, top - g->first * (dt / 1.2) / R));
  }
  if (auto y = interval(refs, "tumbler3d_exp_rt_over_r_asymptote")) t.rows.push_back(box_row(15, 20, 33, y->first, y->second));
  if (auto x = interval(refs, "tumbler3d_max_ratio")) t.rows.push_back(box_row(16, x->first, x->second, 0, 1));
  return t;
}

// Series of the nath3d figure: 1 20d x 20d, 2 40d x 40d, 3 not converged;
// 11.. the paper's values.
Table nath3d_table(const TierResult& r) {
  Table t;
  t.columns = figure_columns();
  std::string problem;
  for (const RecordedRun& run : record_or_empty(problem)) {
    if (!is_kind(run, Kind::nath3d) || !scene_mismatch(run, Kind::nath3d).empty()) continue;
    const nlohmann::json tr = run.tracer();
    if (!tr.is_object()) continue;
    const double series = !tr.value("converged", false) ? 3 : num(run.scene("incline", "length")) == 40 ? 2 : 1;
    t.rows.push_back(point_row(series, num(tr["size_ratio"]), num(tr.value("h", nlohmann::json())),
                               num(tr.value("h_std", nlohmann::json()))));
  }
  const ReferenceSet refs = references_of(r);
  if (auto x = interval(refs, "incline3d_max_ratio")) t.rows.push_back(box_row(11, x->first, x->second, 0, kThinHmax));
  if (auto y = interval(refs, "incline3d_thin_asymptote_h_over_hmax"))
    t.rows.push_back(box_row(12, 6, 12, y->first * kThinHmax, y->second * kThinHmax));
  if (auto y = interval(refs, "incline3d_dt8_h")) t.rows.push_back(box_row(13, 7.85, 8.15, y->first, y->second));
  if (auto y = interval(refs, "incline3d_reverse_depth_range"))
    t.rows.push_back(box_row(14, 5, 12, y->first * kInclineD, y->second * kInclineD));
  if (auto x = interval(refs, "incline3d_thin_transition_start_ratio")) t.rows.push_back(box_row(15, x->first, x->second, 0, kThinHmax));
  if (auto x = interval(refs, "incline3d_thin_saturation_ratio")) t.rows.push_back(box_row(16, x->first, x->second, 0, kThinHmax));
  return t;
}

// Series of the 2D incline figure (h/h_max, as the paper's Fig. planrenor):
// 1, 2, 3 of record at h_max = 0.12, 0.24, 0.36 m, 4 not converged (any);
// 11.. the paper's values.
Table incline2d_table(const TierResult& r) {
  Table t;
  t.columns = figure_columns();
  std::string problem;
  for (const RecordedRun& run : record_or_empty(problem)) {
    if (!is_kind(run, Kind::incline2d) || !scene_mismatch(run, Kind::incline2d).empty()) continue;
    const nlohmann::json tr = run.tracer();
    if (!tr.is_object()) continue;
    const double thickness = num(run.scene("incline", "thickness")), hmax = num(run.summary.value("h_max", nlohmann::json()));
    double series = 4;
    if (tr.value("converged", false))
      for (std::size_t k = 0; k < kIncline2dHmax.size(); ++k)
        if (same(thickness, kIncline2dHmax[k])) series = double(k + 1);
    t.rows.push_back(point_row(series, num(tr["size_ratio"]), num(tr.value("h", nlohmann::json())) / hmax,
                               num(tr.value("h_std", nlohmann::json())) / hmax));
  }
  const ReferenceSet refs = references_of(r);
  if (auto x = interval(refs, "incline2d_max_ratio")) t.rows.push_back(box_row(11, x->first, x->second, 0, 1.1));
  if (auto y = interval(refs, "incline2d_asymptote_h_over_hmax")) t.rows.push_back(box_row(12, 10, 30, y->first, y->second));
  if (auto x = interval(refs, "incline2d_transition_start_ratio")) t.rows.push_back(box_row(13, x->first, x->second, 0, 1.1));
  if (auto x = interval(refs, "incline2d_saturation_ratio")) t.rows.push_back(box_row(14, x->first, x->second, 0, 1.1));
  if (auto x = interval(refs, "incline2d_thin_surface_limit_ratio")) t.rows.push_back(box_row(15, x->first, x->second, 0, 1.1));
  return t;
}

// Which runs of record a figure draws, with their revision and date, and
// which cases of its sweep are still missing (a case counts as present with
// a run of its ratio, and of the flow thickness `hmax` where one is given).
std::string record_findings(Kind a, Kind b, const std::string& sweep_file, double hmax = NAN) {
  std::string problem;
  const std::vector<RecordedRun> runs = record_or_empty(problem);
  std::string md = fmt::format("Results of record from `{}`:\n\n", record_dir());
  if (!problem.empty()) md += "The record cannot be read: " + problem + "\n\n";
  std::set<double> present;
  int n = 0;
  for (const RecordedRun& run : runs) {
    const bool kind_a = is_kind(run, a), kind_b = is_kind(run, b);
    if (!kind_a && !kind_b) continue;
    const std::string mismatch = scene_mismatch(run, kind_a ? a : b);
    const nlohmann::json tr = run.tracer();
    const double ratio = tr.is_object() ? num(tr["size_ratio"]) : NAN;
    const bool of_the_sweep = std::isnan(hmax) || same(num(run.scene("incline", "thickness")), hmax);
    if (mismatch.empty() && tr.is_object() && of_the_sweep) present.insert(std::round(ratio * 1e6) / 1e6);
    const nlohmann::json o = run.origin();
    const std::string state = !mismatch.empty()   ? "not drawn: " + mismatch
                              : !tr.is_object()     ? std::string("not drawn: no tracer")
                              : tr.value("converged", false) ? std::string("converged")
                                                             : std::string("drawn open: not converged");
    const std::string what = a == Kind::nath3d     ? ""
                             : a == Kind::incline2d ? fmt::format("h_max = {:g} m, ", num(run.scene("incline", "thickness")))
                             : run.scene("scene", "dimension") == 2 ? "2D, "
                                                                    : "3D, ";
    md += fmt::format("- `{}`: {}d_t/d = {:g}, {}; {}, finished {}\n", run.name, what, ratio, state,
                      revision_text(o), o["finished_at"].get<std::string>());
    ++n;
  }
  if (n == 0) md += "- none: the figure shows the paper's values only (file runs with `granseg record`).\n";
  if (!sweep_file.empty() && fs::exists(sweep_file)) {
    try {
      std::vector<std::string> missing;
      for (const SweepCase& c : load_sweep(sweep_file).cases)
        for (const std::string& set : c.sets)
          if (set.starts_with("scene.size_ratio=")) {
            const double v = std::stod(set.substr(17));
            if (!present.contains(std::round(v * 1e6) / 1e6)) missing.push_back(fmt::format("{:g}", v));
          }
      md += fmt::format("\nCases of `{}` not yet of record: {}.\n",
                        fs::path(sweep_file).lexically_relative(GRANSEG_SOURCE_DIR).string(),
                        missing.empty() ? std::string("none") : fmt::format("{}", fmt::join(missing, ", ")));
    } catch (const std::exception& e) {
      md += fmt::format("\nThe sweep file {} cannot be read: {}\n", sweep_file, e.what());
    }
  }
  return md;
}

}  // namespace

void add_paper_claims(Tier tier, std::vector<Claim>& out) {
  if (tier != Tier::paper) return;
  add_tumbler2d(out);
  add_tumbler3d(out);
  add_tumbler3d_axial(out);
  add_nath3d(out);
  add_incline2d(out);
}

void add_paper_figures(Tier tier, std::vector<Figure>& out) {
  if (tier != Tier::paper) return;
  out.push_back({"tumbler_rt", "tumbler_rt.gp", "tumbler: R_t/R against d_t/d, results of record and the paper",
                 "Relative radial position R_t/R of the tracer in the half-filled tumbler (D = 48.5 mm, 15 rpm) "
                 "against d_t/d, from the results of record (error bars: R_t's standard deviation over the kept "
                 "passages; open symbols: not converged), with the paper's stated values as boxes (value +- "
                 "tolerance over the ratios each statement covers; paper Figs. tambnath, tambour_2DFin, "
                 "tambour3dfin).",
                 tumbler_table, [](const TierResult&) {
                   return record_findings(Kind::tumbler2d, Kind::tumbler3d, "");
                 }});
  out.push_back({"nath3d", "nath3d.gp", "thin 3D incline (nath3d): h against d_t/d, results of record and the paper",
                 "Equilibrium height h of the tracer centre above the sticky plane z = 0 on the thin 3D incline "
                 "(h_max = 0.112 m, 23 deg) against d_t/d, from the results of record (error bars: h_std; open: "
                 "not converged), with the free surface h_max = 0.112 m and the paper's stated values as boxes "
                 "(paper Fig. nath3d).",
                 nath3d_table, [](const TierResult&) {
                   return record_findings(Kind::nath3d, Kind::nath3d,
                                          std::string(GRANSEG_SOURCE_DIR) + "/experiments/sweeps/nath3d.toml");
                 }});
  out.push_back({"incline2d", "incline2d.gp", "2D incline: h/h_max against d_t/d, results of record and the paper",
                 "Relative equilibrium height h/h_max of the tracer centre above the sticky plane z = 0 on the 2D "
                 "incline (d = 6 mm, 20 deg; h_max the run's measured free surface) against d_t/d, one series for "
                 "each of the paper's flow thicknesses (error bars: h_std / h_max; open: not converged), with the "
                 "line where the thinnest flow's tracer top is flush with its surface and the paper's stated values "
                 "as boxes (paper Figs. planrough and planrenor). The findings list the cases of the thinnest "
                 "flow's sweep not yet of record.",
                 incline2d_table, [](const TierResult&) {
                   return record_findings(Kind::incline2d, Kind::incline2d,
                                          std::string(GRANSEG_SOURCE_DIR) + "/experiments/sweeps/incline2d-thin.toml",
                                          kIncline2dHmax.front());
                 }});
}

}  // namespace granseg::validation
