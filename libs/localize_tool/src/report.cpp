#include "pm/localize_tool/report.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <system_error>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/plot/chart.hpp"
#include "pm/plot/map_canvas.hpp"

namespace pm::localize_tool {

using evaluation::Comparison;
using evaluation::ErrorStats;
using evaluation::EstimatedPose;
using evaluation::Reference;
using evaluation::ReferencePose;

namespace {

constexpr double kCropMarginM = 2.0;
// A map whose longer side is at most this is shown whole: cropping it gains nothing.
constexpr double kSmallMapM = 20.0;
constexpr plot::Color kReferenceColor = plot::kGreen;
constexpr plot::Color kEstimateColor = plot::kMagenta;

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

void ensureFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw io::InputError(dir, "", "report folder: exists and is not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) throw io::InputError(dir, "", "cannot create the report folder: " + ec.message());
}

std::string errorChart(const std::string& what, const std::string& unit, int decimals,
                       const std::vector<double>& distance, const std::vector<double>& error,
                       const ErrorStats& stats) {
  plot::LineChart c;
  c.title = what + " error: mean " + fixed(stats.mean, decimals) + " " + unit + ", max " +
            fixed(stats.max, decimals) + " " + unit + " (" + std::to_string(stats.n) + " poses)";
  c.x_label = "distance travelled along the reference [m]";
  c.y_label = what + " error [" + unit + "]";
  c.series.push_back({"", distance, error, plot::kBlue, 2, false});
  c.x_from_zero = true;
  if (stats.n > 0) c.reference_lines.push_back({stats.mean, "mean", plot::kOrange});
  return plot::renderLineChart(c).png();
}

std::string trajectoryPicture(const MapLayers& map, const std::vector<EstimatedPose>& estimates,
                              const Reference& reference) {
  std::vector<Pose2D> ref, est;
  for (const ReferencePose& r : reference.poses) ref.push_back(r.pose);
  // As compare() measured them, so the picture shows the numbers.
  for (const EstimatedPose& e : estimates) {
    est.push_back(reference.laser_poses ? compose(e.pose, e.mount) : e.pose);
  }
  plot::MapViewParams view;
  const field::GridGeometry2D& g = map.field.geometry();
  const double map_side_m = std::max(g.width, g.height) * g.resolution;
  if (map_side_m > kSmallMapM && !(ref.empty() && est.empty())) {
    plot::WorldBox box = ref.empty() ? plot::WorldBox::around(est) : plot::WorldBox::around(ref);
    if (!est.empty()) box = box.united(plot::WorldBox::around(est));
    view.crop = box.grown(kCropMarginM);
  }
  plot::MapCanvas canvas(map.occupancy, map.field, view);
  // The reference wider, so it still shows where the estimate lies on it.
  canvas.polyline(ref, kReferenceColor, 5);
  canvas.polyline(est, kEstimateColor, 2);
  if (!ref.empty()) canvas.pose(ref.front(), kReferenceColor);
  if (!est.empty()) canvas.pose(est.front(), kEstimateColor);
  const std::string what = reference.laser_poses ? " (laser poses)" : "";
  // A run without --reference has no reference to name: only the estimate is in the key.
  std::vector<plot::LegendEntry> legend;
  if (!ref.empty()) {
    legend.push_back(
        {"reference" + what + ", " + std::to_string(ref.size()) + " poses", kReferenceColor});
  }
  legend.push_back(
      {"estimate" + what + ", " + std::to_string(est.size()) + " poses", kEstimateColor});
  canvas.setLegend(std::move(legend));
  return canvas.png();
}

// At start every hypothesis laid is drawn and counted (the number the console gives),
// the ones the first cycle already killed or merged in orange (grey would vanish in the
// distance ramp); at convergence the living.
std::string hypothesesPicture(const MapLayers& map,
                              const std::vector<global::HypothesisSnapshot>& hyps,
                              std::uint32_t chosen, const std::string& title, bool laid) {
  plot::MapCanvas canvas(map.occupancy, map.field);
  std::size_t alive = 0, gone = 0;
  for (const global::HypothesisSnapshot& h : hyps) {
    const bool dead =
        h.state == global::HypothesisState::kKilled || h.state == global::HypothesisState::kMerged;
    if (dead && !laid) continue;
    if (dead) {
      ++gone;
      canvas.pose(h.pose, plot::kOrange, 4.0, 1);
      continue;
    }
    ++alive;
    canvas.pose(h.pose, h.id == chosen ? plot::kGreen : plot::kMagenta, h.id == chosen ? 9.0 : 4.0,
                h.id == chosen ? 3 : 1);
  }
  std::vector<plot::LegendEntry> legend;
  if (laid) {
    legend.push_back(
        {title + ": " + std::to_string(alive + gone) + " hypotheses laid", plot::kMagenta});
    if (gone > 0) {
      legend.push_back(
          {std::to_string(gone) + " killed or merged in the first cycle", plot::kOrange});
    }
  } else {
    legend.push_back({title + ": " + std::to_string(alive) + " hypotheses", plot::kMagenta});
  }
  legend.push_back({"chosen", plot::kGreen});
  canvas.setLegend(std::move(legend));
  return canvas.png();
}

std::string survivorChart(const std::vector<global::HypothesisSnapshot>& hyps, std::uint32_t chosen,
                          bool score) {
  plot::BarChart c;
  c.title = score ? "Score of each survivor at the decision (METHOD 4.2.5)"
                  : "Cost of each survivor at the decision";
  c.x_label = "hypothesis id (chosen: " + std::to_string(chosen) + ")";
  c.y_label = score ? "score [points]" : "cost E";
  // One bar per survivor, coloured by whether it was chosen (NaN: no bar in that series);
  // "others" only when there are others.
  constexpr double kNoBar = std::numeric_limits<double>::quiet_NaN();
  plot::BarSeries chosen_bar{"chosen", {}, plot::kGreen}, other{"others", {}, plot::kBlue};
  bool any_other = false;
  for (const global::HypothesisSnapshot& h : hyps) {
    if (h.state == global::HypothesisState::kKilled ||
        h.state == global::HypothesisState::kMerged) {
      continue;
    }
    c.categories.push_back(std::to_string(h.id));
    const double v = score ? h.score : h.cost;
    chosen_bar.values.push_back(h.id == chosen ? v : kNoBar);
    other.values.push_back(h.id == chosen ? kNoBar : v);
    any_other = any_other || h.id != chosen;
  }
  c.series = {chosen_bar};
  if (any_other) c.series.push_back(other);
  c.one_bar_per_category = true;
  return plot::renderBarChart(c).png();
}

}  // namespace

std::vector<std::string> writeGlobalReport(
    const std::string& dir, const MapLayers& map,
    const std::vector<global::HypothesisSnapshot>& at_start,
    const std::vector<global::HypothesisSnapshot>& at_convergence,
    const std::vector<global::HypothesisSnapshot>& at_decision, std::uint32_t chosen) {
  ensureFolder(dir);
  const std::filesystem::path folder(dir);
  std::vector<std::string> written;
  const auto write = [&](const std::string& name, const std::string& png) {
    const std::string path = (folder / name).string();
    io::writeFileAtomically(path, png);
    written.push_back(path);
  };
  // Paper Figs. 10 / 18 and 11 / 19.
  if (!at_start.empty()) {
    write("hypotheses_start.png", hypothesesPicture(map, at_start, chosen, "at start", true));
  }
  if (!at_convergence.empty()) {
    write("hypotheses_converged.png",
          hypothesesPicture(map, at_convergence, chosen, "at convergence", false));
  } else if (!at_decision.empty()) {
    // The margin rule (issue 27) may choose before METHOD §4.2.4's convergence: the
    // survivors at the decision stand in for Figs. 11 / 19, and the title says so.
    write("hypotheses_converged.png",
          hypothesesPicture(map, at_decision, chosen, "at the decision (before convergence)",
                            false));
  }
  // Figs. 12-13 / 20-21.
  if (!at_decision.empty()) {
    write("decision_cost.png", survivorChart(at_decision, chosen, false));
    write("decision_score.png", survivorChart(at_decision, chosen, true));
  }
  return written;
}

std::vector<std::string> writeTrackingReport(const std::string& dir, const MapLayers& map,
                                             const std::vector<EstimatedPose>& estimates,
                                             const Reference& reference,
                                             const Comparison& comparison) {
  ensureFolder(dir);
  const std::filesystem::path folder(dir);
  const std::string position = (folder / "position_error.png").string();
  const std::string heading = (folder / "heading_error.png").string();
  const std::string trajectory = (folder / "trajectory.png").string();
  std::vector<std::string> written;
  if (!reference.poses.empty()) {
    // Paper Figs. 16 / 24 and 17 / 25.
    io::writeFileAtomically(position, errorChart("Position", "m", 3, comparison.distance_m,
                                                 comparison.position_error_m, comparison.position));
    io::writeFileAtomically(heading, errorChart("Heading", "deg", 2, comparison.distance_m,
                                                comparison.heading_error_deg, comparison.heading));
    written = {position, heading};
  }
  io::writeFileAtomically(trajectory, trajectoryPicture(map, estimates, reference));
  written.push_back(trajectory);
  return written;
}

}  // namespace pm::localize_tool
