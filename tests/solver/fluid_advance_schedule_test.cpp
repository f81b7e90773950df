// Each fluid advance integrates exactly the DEM steps since the previous one, however the
// interval changes (issue 20: before, an advance integrated the previous interval's
// deformation over the length of the next one).
#include <gtest/gtest.h>

#include <vector>

#include "fluid_advance_schedule.hpp"

namespace porodem {
namespace {

TEST(FluidAdvanceSchedule, EachAdvanceIntegratesTheStepsSinceThePreviousOne) {
  // The intervals the fluid allows after each advance, changing every time.
  const std::vector<std::int64_t> chosen = {5, 2, 7, 1, 1, 4, 3};
  FluidAdvanceSchedule schedule(3);
  std::int64_t previous = -1, integrated = 0, k = 0;
  for (std::int64_t step = 0; step < 40 && k < static_cast<std::int64_t>(chosen.size()); ++step) {
    if (!schedule.due(step)) continue;
    const std::int64_t n = schedule.steps_to_integrate(step);
    if (step == 0) EXPECT_EQ(n, 3);           // the first interval, ahead: nothing has moved yet
    else EXPECT_EQ(n, step - previous) << step;  // the steps since the previous advance
    integrated += n;
    previous = step;
    schedule.advanced(step, chosen[k++]);
    EXPECT_EQ(schedule.every(), chosen[k - 1]);
  }
  EXPECT_EQ(k, static_cast<std::int64_t>(chosen.size()));
  // The fluid's clock is the DEM's at the last advance plus the first interval.
  EXPECT_EQ(integrated, previous + 3);
}

TEST(FluidAdvanceSchedule, ConstantIntervalAdvancesEveryIntervalSteps) {
  FluidAdvanceSchedule schedule(1);
  int advances = 0;
  for (std::int64_t step = 0; step < 10; ++step)
    if (schedule.due(step)) {
      EXPECT_EQ(schedule.steps_to_integrate(step), 1);
      schedule.advanced(step, 1);
      ++advances;
    }
  EXPECT_EQ(advances, 10);
}

}  // namespace
}  // namespace porodem
