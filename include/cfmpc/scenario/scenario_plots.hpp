#pragma once
// The plots of a scenario run, drawn by gnuplot from log.csv: the contact-force magnitudes (true
// and fed back, per link that was ever touched, over shading where one and where two or more
// contacts were active), the end-effector position against its reference, and the histogram of
// the controller's update times. ScenarioPlots gathers, period by period, what log.csv does not
// hold (the shading and the touched links); write() leaves plots.gp and solve_time_histogram.dat
// in the run's directory and runs gnuplot on them if it is installed.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "cfmpc/scenario/period_record.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_log.hpp"

namespace cfmpc {
namespace detail {

// Intervals [start, end) in which a condition held, merged across gaps shorter than `bridge`.
struct TimeSpans {
  std::vector<std::pair<double, double>> spans;  // [s]
  bool open = false;
  void sample(bool on, double t, double period, double bridge);
};

}  // namespace detail

class ScenarioPlots {
 public:
  ScenarioPlots(const Scenario& scenario, int joints, double control_period);

  // The true contacts of the period of `record`.
  void sample(const PeriodRecord& record);
  // `columns`: log.csv's; `solve_times` [s]: every update's. Progress messages (gnuplot missing or
  // failing) go to `progress` if set.
  void write(const std::filesystem::path& directory, const std::vector<LogColumn>& columns,
             const std::vector<double>& solve_times, std::ostream* progress) const;

 private:
  std::string name_;
  double duration_;                 // [s]
  double force_limit_;              // [N], the dashed line: the barrier's λ_max (15 N without a barrier)
  double period_;                   // [s]
  std::vector<bool> link_touched_;  // n+1, per link: it had a true contact in some period
  detail::TimeSpans one_contact_, two_contacts_;
};

}  // namespace cfmpc
