// The calibrations table (schema migration 4): stored, listed, state changes only while
// running, and a calibration finishes once.
#include <gtest/gtest.h>

#include "jobs/store/job_store.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem {
namespace {

TEST(CalibrationStore, StoresListsAndFinishesOnce) {
  const auto path = testing::fresh_dir("calibration-store") + "/jobs.db";
  std::int64_t id = 0;
  {
    JobStore store(path);
    id = store.insert_calibration({{"free", {"contact_modulus_gpa"}}}, {{"iterations", nlohmann::json::array()}});
    EXPECT_EQ(store.count_calibrations(), 1);
    EXPECT_EQ(store.running_calibrations().size(), 1u);
    EXPECT_TRUE(store.update_calibration_state(id, {{"iterations", {1}}}));
  }
  JobStore store(path);  // reopened: what was committed is there
  auto c = store.calibration(id);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->status, JobStatus::running);
  EXPECT_EQ(c->request["free"][0], "contact_modulus_gpa");
  EXPECT_EQ(c->state["iterations"].size(), 1u);
  EXPECT_FALSE(c->created_at.empty());
  EXPECT_TRUE(c->finished_at.empty());

  EXPECT_TRUE(store.finish_calibration(id, JobStatus::succeeded, "converged", "done", {{"iterations", {1, 2}}}));
  EXPECT_FALSE(store.finish_calibration(id, JobStatus::cancelled, "cancelled", "late", {}));
  EXPECT_FALSE(store.update_calibration_state(id, {{"iterations", {}}}));
  c = store.calibration(id);
  EXPECT_EQ(c->status, JobStatus::succeeded);
  EXPECT_EQ(c->stop_reason, "converged");
  EXPECT_EQ(c->state["iterations"].size(), 2u);
  EXPECT_FALSE(c->finished_at.empty());
  EXPECT_TRUE(store.running_calibrations().empty());
  EXPECT_EQ(store.calibrations(10, 0).size(), 1u);
  EXPECT_TRUE(store.calibrations(10, 1).empty());
  EXPECT_FALSE(store.calibration(id + 1));
}

}  // namespace
}  // namespace porodem
