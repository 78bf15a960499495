// calc and calcDiff of every cost in cost_cases.hpp allocate nothing (they run ~6 times per MPC
// update at 20 kHz). Every heap allocation in this binary goes through malloc and its family,
// interposed by tests/support/count_allocations.cpp (glibc lets an executable do so; operator new
// and Eigen's aligned_malloc call malloc), which count while a cost is being evaluated.

#include <gtest/gtest.h>

#include <cstddef>
#include <memory>

#include "cost_cases.hpp"
#include "support/count_allocations.hpp"

namespace cfmpc {
namespace {

using test::CountAllocations;

TEST(CountAllocations, SeesMallocAndNew) {
  CountAllocations counter;
  auto vector = std::make_unique<Eigen::VectorXd>(100);
  const long after_new = counter.count();
  EXPECT_GE(after_new, 2);  // the object and Eigen's storage
}

class CostAllocation : public ::testing::TestWithParam<test::CostCase> {};

TEST_P(CostAllocation, CalcAndCalcDiffAllocateNothing) {
  const test::CostCase& c = GetParam();
  const Model& model = test::lwr();
  const int nu = model.nv();
  const std::unique_ptr<Cost> cost = c.make(model);
  test::CaseNode sample(model, *cost, 61);
  const std::unique_ptr<CostData> data = cost->createData(model, nu);
  ActionData out(2 * model.nv(), nu);
  for (int s = 0; s < 4; ++s) {
    sample.draw(c, *cost);
    const bool terminal = !cost->usesControl() && s % 2 == 1;
    const NodeState node = sample.node(terminal);
    long allocations = 0;
    {
      CountAllocations counter;
      cost->calc(*data, node);
      cost->calcDiff(*data, node, 0.025, out);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "state " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(AllCosts, CostAllocation, ::testing::ValuesIn(test::costCases()),
                         [](const ::testing::TestParamInfo<test::CostCase>& info) { return info.param.name; });

}  // namespace
}  // namespace cfmpc
