// The gnuplot script and the solve-time histogram of a scenario run (see scenario_plots.hpp).

#include "cfmpc/scenario/scenario_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <string>

namespace cfmpc {

namespace detail {

void TimeSpans::sample(bool on, double t, double period, double bridge) {
  if (on && !open) {
    if (!spans.empty() && t - spans.back().second < bridge) spans.back().second = t + period;
    else spans.emplace_back(t, t + period);
    open = true;
  } else if (on) {
    spans.back().second = t + period;
  } else {
    open = false;
  }
}

}  // namespace detail

namespace {

// Contacts shaded as one span when they broke off for less than this [s].
constexpr double kShadingBridge = 0.05;

// Binned here: gnuplot's own binning needs the whole log, and the log may be decimated while every
// update's time matters.
void writeSolveTimeHistogram(const std::filesystem::path& path, const std::vector<double>& solve_times) {
  std::vector<double> us(solve_times.size());
  std::transform(solve_times.begin(), solve_times.end(), us.begin(), [](double s) { return s * 1e6; });
  std::sort(us.begin(), us.end());
  const double top = us.empty() ? 1.0 : std::max(1.0, us[static_cast<size_t>(0.995 * (us.size() - 1))] * 1.2);
  const int bins = 60;
  std::vector<int> counts(bins + 1, 0);  // the last bin: everything above `top`
  for (double u : us) ++counts[static_cast<size_t>(std::min<double>(bins, std::floor(u / top * bins)))];
  std::ofstream h(path);
  h << "# bin centre [us], updates; the last row counts all updates above " << top << " us\n";
  for (int b = 0; b <= bins; ++b) h << (b + 0.5) * top / bins << " " << counts[static_cast<size_t>(b)] << "\n";
}

}  // namespace

ScenarioPlots::ScenarioPlots(const Scenario& scenario, int joints, double control_period)
    : name_(scenario.name),
      duration_(scenario.duration),
      force_limit_(scenario.controller.ocp.barrier.weight > 0.0 ? scenario.controller.ocp.barrier.maximum_force : 15.0),
      period_(control_period),
      link_touched_(static_cast<size_t>(joints) + 1, false) {}

void ScenarioPlots::sample(const PeriodRecord& record) {
  for (const TrueContact& c : record.step->contacts) link_touched_[static_cast<size_t>(c.link)] = true;
  const size_t in_contact = record.step->contacts.size();
  one_contact_.sample(in_contact >= 1, record.time, period_, kShadingBridge);
  two_contacts_.sample(in_contact >= 2, record.time, period_, kShadingBridge);
}

void ScenarioPlots::write(const std::filesystem::path& dir, const std::vector<LogColumn>& columns,
                          const std::vector<double>& solve_times, std::ostream* progress) const {
  writeSolveTimeHistogram(dir / "solve_time_histogram.dat", solve_times);
  const auto column = [&](const std::string& name) { return logColumnNumber(columns, name); };
  const int time = column("time");
  std::ofstream gp(dir / "plots.gp");
  gp << "# Plots of " << name_ << " (written by cfmpc_scenario; rerun with `gnuplot plots.gp` here).\n"
     << "set datafile separator ','\nset terminal pngcairo size 1200,500 font ',11'\nset grid\n";
  gp << "set output 'contact_force.png'\nset title 'Contact-force magnitude (shaded: in contact; darker: two or more contacts)'\n"
     << "set xlabel 'time [s]'\nset ylabel '|{/Symbol l}| [N]'\nset xrange [0:" << duration_ << "]\n";
  int object = 1;
  for (const auto& s : one_contact_.spans)
    gp << "set object " << object++ << " rect from " << s.first << ", graph 0 to " << s.second
       << ", graph 1 fc rgb '#e4e4e4' fs solid noborder behind\n";
  for (const auto& s : two_contacts_.spans)
    gp << "set object " << object++ << " rect from " << s.first << ", graph 0 to " << s.second
       << ", graph 1 fc rgb '#bcbcbc' fs solid noborder behind\n";
  gp << "plot " << force_limit_ << " with lines dt 2 lw 2 lc rgb 'red' title '" << force_limit_ << " N limit'";
  for (size_t k = 1; k < link_touched_.size(); ++k) {
    if (!link_touched_[k]) continue;
    const std::string link = "link" + std::to_string(k);
    gp << ", 'log.csv' using " << time << ":" << column(link + "_true_force_norm") << " with lines lw 2 title 'link " << k
       << " (true)'"
       << ", 'log.csv' using " << time << ":" << column(link + "_feedback_force_norm") << " with lines dt 3 title 'link "
       << k << " (fed back)'";
  }
  gp << "\nunset object\nunset title\n";
  gp << "set output 'end_effector.png'\nset terminal pngcairo size 1200,900 font ',11'\nset multiplot layout 3,1 title "
        "'End-effector position p_{ee} and reference p_{des}'\n";
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (a < 2) gp << "unset xlabel\n";
    else gp << "set xlabel 'time [s]'\n";
    gp << "set ylabel '" << axes[a] << " [m]'\nplot 'log.csv' using " << time << ":" << column(std::string("ee_") + axes[a])
       << " with lines lw 2 title 'p_{ee}', 'log.csv' using " << time << ":" << column(std::string("ref_") + axes[a])
       << " with lines dt 2 lw 2 title 'p_{des}'\n";
  }
  gp << "unset multiplot\n";
  gp << "set terminal pngcairo size 900,500 font ',11'\nset output 'solve_time_histogram.png'\nset datafile separator whitespace\n"
     << "set title 'Controller update time (" << solve_times.size() << " updates)'\nset xlabel 'update time [us]'\n"
     << "set ylabel 'updates'\nset xrange [*:*]\nset style fill solid 0.6\n"
     << "plot 'solve_time_histogram.dat' using 1:2 with boxes notitle\n";
  gp.close();
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    if (progress) *progress << "gnuplot not found: wrote plots.gp but no PNG (install gnuplot-nox)\n";
    return;
  }
  const std::string command = "cd '" + dir.string() + "' && gnuplot plots.gp";
  if (std::system(command.c_str()) != 0 && progress) *progress << "gnuplot failed on " << (dir / "plots.gp").string() << "\n";
}

}  // namespace cfmpc
