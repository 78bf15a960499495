#pragma once
// log.csv of a scenario run: one row every Scenario::log_every control periods. Each column is
// defined once, by its name and how its value is taken from the period (PeriodRecord); the header,
// the rows and the plots' column numbers (logColumnNumber) all come from that definition.
//
// The columns, for a robot of n joints: time; q1..qn, v1..vn, u1..un (the torque sent to the
// plant); ee_x..z, ref_x..z (p_ee and p_des); per link k = 1..n, for the true contact and then the
// fed-back one, link<k>_<true|feedback>_point_{x,y,z}, _force_{x,y,z}, _force_norm (nan without a
// contact); solve_time_ms, iterations, status, active_contacts of the latest update; updated.

#include <cstdio>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "cfmpc/scenario/period_record.hpp"

namespace cfmpc {

// One cell: a real number (printed with the column's real_format), an integer, or a word.
using LogValue = std::variant<double, int, const char*>;

struct LogColumn {
  std::string name;
  std::function<LogValue(const PeriodRecord&)> value;
  const char* real_format = "%.6g";  // printf conversion of a real value
};

// The columns of log.csv, in order, for a robot of `joints` joints (nq == nv).
std::vector<LogColumn> scenarioLogColumns(int joints);
// The number of the column `name`, counted from 1 as gnuplot counts; throws std::invalid_argument
// if there is none.
int logColumnNumber(const std::vector<LogColumn>& columns, const std::string& name);

// The open log file: its header written at construction, a row per write().
class ScenarioLog {
 public:
  // Throws std::runtime_error if `path` cannot be written.
  ScenarioLog(const std::string& path, std::vector<LogColumn> columns);
  ~ScenarioLog();
  ScenarioLog(const ScenarioLog&) = delete;
  ScenarioLog& operator=(const ScenarioLog&) = delete;

  void write(const PeriodRecord& record);
  const std::vector<LogColumn>& columns() const { return columns_; }

 private:
  std::FILE* file_ = nullptr;
  std::vector<LogColumn> columns_;
};

}  // namespace cfmpc
