// The jobs commands run as, one instance each, found by the table's JobId (contract "job").
#pragma once

#include "balance_job.h"
#include "bench_jobs.h"
#include "context.h"
#include "float_common.h"
#include "homing_job.h"
#include "job.h"
#include "mission_job.h"
#include "ota_job.h"
#include "power_test_job.h"
#include "replay_job.h"

namespace fs::espa {

struct Jobs {
  explicit Jobs(Context& ctx)
      : mission(ctx),
        replay(ctx),
        log_fetch(ctx, ReplayJob::Rows::FullLog),
        homing(ctx),
        balance(ctx),
        test_steps(ctx),
        syringe_set(ctx),
        pid_hold(ctx, false),
        pid_step(ctx, true),
        ota(ctx),
        power_test(ctx) {}

  MissionJob mission;
  ReplayJob replay;
  ReplayJob log_fetch;  // LOG_FETCH: the same replay over every row
  HomingJob homing;
  BalanceJob balance;
  TestStepsJob test_steps;
  SyringeSetJob syringe_set;
  PidBenchJob pid_hold;
  PidBenchJob pid_step;
  OtaJob ota;
  PowerTestJob power_test;

  // The instance of `id`; nullptr for JobId::None.
  Job* find(JobId id);
};

}  // namespace fs::espa
