// log.csv: the column definitions and the writer (see scenario_log.hpp).

#include "cfmpc/scenario/scenario_log.hpp"

#include <limits>
#include <stdexcept>
#include <utility>

namespace cfmpc {
namespace {

// A contact's point and force [m], [N], world; both null without a contact on the link.
struct ContactCells {
  const Eigen::Vector3d* point = nullptr;
  const Eigen::Vector3d* force = nullptr;
};

ContactCells trueContactOf(const PeriodRecord& r, int link) {
  const TrueContact* c = r.step->contactOf(link);
  return c ? ContactCells{&c->point, &c->force} : ContactCells{};
}

// The feedback entry naming the link (the last one, should there be several).
ContactCells feedbackOf(const PeriodRecord& r, int link) {
  const ContactFeedback* f = nullptr;
  for (const ContactFeedback& candidate : r.feedback)
    if (candidate.link == link) f = &candidate;
  return f ? ContactCells{&f->point, &f->force} : ContactCells{};
}

}  // namespace

std::vector<LogColumn> scenarioLogColumns(int joints) {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();  // printed as nan
  const char* const axes[] = {"x", "y", "z"};
  std::vector<LogColumn> columns;
  columns.push_back({"time", [](const PeriodRecord& r) -> LogValue { return r.time; }, "%.4f"});
  for (int j = 0; j < joints; ++j)
    columns.push_back({"q" + std::to_string(j + 1), [j](const PeriodRecord& r) -> LogValue { return r.step->q(j); }});
  for (int j = 0; j < joints; ++j)
    columns.push_back({"v" + std::to_string(j + 1), [j](const PeriodRecord& r) -> LogValue { return r.step->v(j); }});
  for (int j = 0; j < joints; ++j)
    columns.push_back({"u" + std::to_string(j + 1), [j](const PeriodRecord& r) -> LogValue { return (*r.applied_torque)(j); }});
  for (int a = 0; a < 3; ++a)
    columns.push_back({std::string("ee_") + axes[a], [a](const PeriodRecord& r) -> LogValue { return (*r.end_effector)(a); }});
  for (int a = 0; a < 3; ++a)
    columns.push_back({std::string("ref_") + axes[a], [a](const PeriodRecord& r) -> LogValue { return r.reference->position(a); }});
  using ContactOf = ContactCells (*)(const PeriodRecord&, int);
  const std::pair<const char*, ContactOf> groups[] = {{"true", trueContactOf}, {"feedback", feedbackOf}};
  for (int k = 1; k <= joints; ++k)
    for (const auto& [group, of] : groups) {
      const std::string prefix = "link" + std::to_string(k) + "_" + group + "_";
      for (int a = 0; a < 3; ++a)
        columns.push_back({prefix + "point_" + axes[a], [of = of, k, a](const PeriodRecord& r) -> LogValue {
                             const ContactCells c = of(r, k);
                             return c.point ? (*c.point)(a) : kNone;
                           }});
      for (int a = 0; a < 3; ++a)
        columns.push_back({prefix + "force_" + axes[a], [of = of, k, a](const PeriodRecord& r) -> LogValue {
                             const ContactCells c = of(r, k);
                             return c.force ? (*c.force)(a) : kNone;
                           }});
      columns.push_back({prefix + "force_norm", [of = of, k](const PeriodRecord& r) -> LogValue {
                           const ContactCells c = of(r, k);
                           return c.force ? c.force->norm() : kNone;
                         }});
    }
  columns.push_back({"solve_time_ms", [](const PeriodRecord& r) -> LogValue { return r.command->solve_time * 1e3; }});
  columns.push_back({"iterations", [](const PeriodRecord& r) -> LogValue { return r.command->iterations; }});
  columns.push_back({"status", [](const PeriodRecord& r) -> LogValue { return toString(r.command->status); }});
  columns.push_back({"active_contacts", [](const PeriodRecord& r) -> LogValue { return r.command->active_contacts; }});
  columns.push_back({"updated", [](const PeriodRecord& r) -> LogValue { return r.updated ? 1 : 0; }});
  return columns;
}

int logColumnNumber(const std::vector<LogColumn>& columns, const std::string& name) {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<int>(i) + 1;
  throw std::invalid_argument("log.csv has no column '" + name + "'");
}

ScenarioLog::ScenarioLog(const std::string& path, std::vector<LogColumn> columns)
    : file_(std::fopen(path.c_str(), "w")), columns_(std::move(columns)) {
  if (!file_) throw std::runtime_error("cannot write " + path);
  for (size_t i = 0; i < columns_.size(); ++i) std::fprintf(file_, i ? ",%s" : "%s", columns_[i].name.c_str());
  std::fputc('\n', file_);
}

ScenarioLog::~ScenarioLog() { std::fclose(file_); }

void ScenarioLog::write(const PeriodRecord& record) {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) std::fputc(',', file_);
    const LogValue value = columns_[i].value(record);
    if (const double* real = std::get_if<double>(&value)) std::fprintf(file_, columns_[i].real_format, *real);
    else if (const int* integer = std::get_if<int>(&value)) std::fprintf(file_, "%d", *integer);
    else std::fputs(std::get<const char*>(value), file_);
  }
  std::fputc('\n', file_);
}

}  // namespace cfmpc
