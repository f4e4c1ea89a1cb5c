#include "jobs.h"

namespace fs::espa {

Job* Jobs::find(JobId id) {
  switch (id) {  // -Wswitch: a job added to the contract needs its instance here
    case JobId::None:
      return nullptr;
    case JobId::Mission:
      return &mission;
    case JobId::Replay:
      return &replay;
    case JobId::LogFetch:
      return &log_fetch;
    case JobId::Homing:
      return &homing;
    case JobId::Balance:
      return &balance;
    case JobId::TestSteps:
      return &test_steps;
    case JobId::SyringeSet:
      return &syringe_set;
    case JobId::PidHold:
      return &pid_hold;
    case JobId::PidStep:
      return &pid_step;
    case JobId::Ota:
      return &ota;
    case JobId::PowerTest:
      return &power_test;
  }
  return nullptr;
}

}  // namespace fs::espa
