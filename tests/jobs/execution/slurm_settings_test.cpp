// The one table of Slurm settings behind `porodem serve --slurm-*` and PORODEM_SLURM_*.
#include "jobs/execution/slurm_settings.hpp"

#include <cstdlib>
#include <stdexcept>

#include <gtest/gtest.h>

namespace porodem {
namespace {

TEST(SlurmSettings, LimitsOfTheNumbers) {
  SlurmSettings s;
  set_slurm_setting(s, "slurm-cpus-per-task", "1024");
  EXPECT_EQ(s.cpus_per_task, 1024);
  for (const char* bad : {"0", "1025", "2.5", "", "four"})
    EXPECT_THROW(set_slurm_setting(s, "slurm-cpus-per-task", bad), std::invalid_argument) << bad;
  set_slurm_setting(s, "slurm-throttle", "0");
  EXPECT_EQ(s.array_throttle, 0);
  EXPECT_THROW(set_slurm_setting(s, "slurm-throttle", "100001"), std::invalid_argument);
  EXPECT_THROW(set_slurm_setting(s, "slurm-throttle", "-1"), std::invalid_argument);
  set_slurm_setting(s, "slurm-poll", "0.3");
  EXPECT_DOUBLE_EQ(s.poll_interval_s, 0.3);
  for (const char* bad : {"0", "-1", "nan", "inf", "1s"})
    EXPECT_THROW(set_slurm_setting(s, "slurm-poll", bad), std::invalid_argument) << bad;
  EXPECT_THROW(set_slurm_setting(s, "slurm-bogus", "1"), std::invalid_argument);
}

TEST(SlurmSettings, SignalGraceIsSecondsSlurmAccepts) {
  SlurmSettings s;
  EXPECT_EQ(s.signal_grace_s, 120);
  set_slurm_setting(s, "slurm-signal-grace", "0");
  EXPECT_EQ(s.signal_grace_s, 0);
  set_slurm_setting(s, "slurm-signal-grace", "65535");
  EXPECT_EQ(s.signal_grace_s, 65535);
  for (const char* bad : {"-1", "65536", "2m", "1.5", ""}) {
    try {
      set_slurm_setting(s, "slurm-signal-grace", bad);
      ADD_FAILURE() << bad << " must be refused";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--slurm-signal-grace must be a whole number in [0, 65535]"),
                std::string::npos) << e.what();
    }
  }
}

TEST(SlurmSettings, TimeLimitsInSbatchFormats) {
  EXPECT_EQ(slurm_time_limit_s("30"), 1800);
  EXPECT_EQ(slurm_time_limit_s("5:30"), 330);
  EXPECT_EQ(slurm_time_limit_s("2:00:00"), 7200);
  EXPECT_EQ(slurm_time_limit_s("1-12"), 129600);
  EXPECT_EQ(slurm_time_limit_s("1-0:30"), 88200);
  EXPECT_EQ(slurm_time_limit_s("1-0:30:15"), 88215);
  for (const char* unknown : {"", "INFINITE", "UNLIMITED", "1h", "1:2:3:4", "-5", "1-"})
    EXPECT_FALSE(slurm_time_limit_s(unknown).has_value()) << unknown;
}

TEST(SlurmSettings, GraceMustLeaveTheRunTime) {
  SlurmSettings s;
  // 240 s: the default 120 s of grace, a minute early, a minute of work. A std::string, not
  // the literal: GCC 12 at -O3 warns on this assignment from a short literal (-Wrestrict, a
  // false positive inside char_traits).
  s.time_limit = std::string("4");
  EXPECT_NO_THROW(check_slurm_settings(s));
  s.time_limit = "3:59";
  try {
    check_slurm_settings(s);
    ADD_FAILURE() << "120 s of grace in a 239 s limit must be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--slurm-signal-grace 120 s needs a --slurm-time of at least 240 s"), std::string::npos) << what;
    EXPECT_NE(what.find("\"3:59\" (239 s)"), std::string::npos) << what;
  }
  s.signal_grace_s = 0;
  EXPECT_NO_THROW(check_slurm_settings(s)) << "no warning, nothing to leave room for";
  s.signal_grace_s = 120;
  s.time_limit = "";
  EXPECT_NO_THROW(check_slurm_settings(s)) << "the partition's limit is not known here";
}

TEST(SlurmSettings, SbatchArgumentsAreWords) {
  SlurmSettings s;
  set_slurm_setting(s, "slurm-sbatch-args", " --qos=short  --mem=2G ");
  EXPECT_EQ(s.extra_sbatch_args, (std::vector<std::string>{"--qos=short", "--mem=2G"}));
}

TEST(SlurmSettings, EnvironmentUsesTheSameTable) {
  ::setenv("PORODEM_SLURM_CPUS_PER_TASK", "4", 1);
  ::setenv("PORODEM_SLURM_PARTITION", "compute", 1);
  const SlurmSettings s = SlurmSettings::from_environment({});
  EXPECT_EQ(s.cpus_per_task, 4);
  EXPECT_EQ(s.partition, "compute");
  ::setenv("PORODEM_SLURM_CPUS_PER_TASK", "5000", 1);
  try {
    SlurmSettings::from_environment({});
    ADD_FAILURE() << "5000 CPUs per task must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PORODEM_SLURM_CPUS_PER_TASK"), std::string::npos) << e.what();
  }
  ::unsetenv("PORODEM_SLURM_CPUS_PER_TASK");
  ::unsetenv("PORODEM_SLURM_PARTITION");
}

TEST(SlurmSettings, HelpListsEveryFlagAndVariable) {
  const std::string help = slurm_settings_help();
  for (const auto& f : slurm_setting_fields()) {
    EXPECT_NE(help.find("--" + std::string(f.flag) + " "), std::string::npos) << f.flag;
    EXPECT_NE(help.find(std::string(f.env)), std::string::npos) << f.env;
    EXPECT_TRUE(is_slurm_setting_flag(f.flag));
  }
  EXPECT_FALSE(is_slurm_setting_flag("executor"));
}

}  // namespace
}  // namespace porodem
