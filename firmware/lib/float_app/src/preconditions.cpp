#include "preconditions.h"

#include <cstdio>
#include <cstring>

namespace fs::espa {

MissionProfile profileFrom(const CommandFrame& f) {
  const args::ProfileSet a = args::ProfileSet::of(f);
  return MissionProfile{a.count,  a.deep_bottom_m,     a.shallow_top_m,   a.tolerance_m,
                        a.hold_s, a.descent_timeout_s, a.ascent_timeout_s};
}

bool preconditionHolds(const Context& ctx, const CommandSpec& spec, const CommandFrame& f, char* err,
                       size_t cap) {
  switch (spec.precondition) {  // -Wswitch: a precondition added to the contract needs its check here
    case Precondition::None:
      return true;
    case Precondition::MotionAllowed:
      if (!ctx.motion.homed()) {
        std::snprintf(err, cap, "the syringe is not homed; send HOME_MOTOR first");
        return false;
      }
      if (ctx.motion.latched()) {
        std::snprintf(err, cap, "emergency stop latched (%s); send HOME_MOTOR first",
                      ctx.motion.latchReason());
        return false;
      }
      return true;
    case Precondition::Homed:
      // BALANCE clears a latched stop itself, so only homing is required (the seed's wording).
      if (!ctx.motion.homed()) {
        std::snprintf(err, cap, "Balance: homing required (send HOME_MOTOR first)");
        return false;
      }
      return true;
    case Precondition::OtaPortal:
      if (ctx.hw.ota == nullptr) {
        std::snprintf(err, cap, "not available: this build has no OTA portal");
        return false;
      }
      return true;
    case Precondition::ControllerName: {
      const args::ControllerSet a = args::ControllerSet::of(f);
      if (std::strcmp(a.name, "pid") != 0 && std::strcmp(a.name, "cascade") != 0) {
        std::snprintf(err, cap, "name=\"%s\" unknown (valid: pid, cascade)", a.name);
        return false;
      }
      return true;
    }
    case Precondition::CascadeParam: {
      const args::CascadeSet a = args::CascadeSet::of(f);
      const control::CascadeParamSpec* p = control::findCascadeParam(a.name);
      if (p == nullptr) {
        std::snprintf(err, cap, "name=\"%s\" unknown (CASCADE_GET lists the names)", a.name);
        return false;
      }
      control::CascadeParams next = ctx.cascade.params();
      next.*(p->field) = a.value;
      char why[kReplyTextLen];
      if (!control::validateCascadeParams(next, why, sizeof why)) {
        // Bounded: an -O3 build (-Werror) proves the reply text cannot hold the longest reason.
        std::snprintf(err, cap, "%.160s", why);
        return false;
      }
      // The whole profile must still hold with it (a longer float_length_m can make the mission's
      // shallow band overlap its deep band).
      ProfileImage img = ctx.liveProfile();
      img.setF32(static_cast<size_t>(findProfileField(a.name)), a.value);
      if (!checkProfileImage(img, why, sizeof why)) {
        std::snprintf(err, cap, "%.160s", why);
        return false;
      }
      return true;
    }
    case Precondition::ProfileField: {
      const args::ConfigSet a = args::ConfigSet::of(f);
      const int field = findProfileField(a.name);
      if (field < 0 || !configSettable(static_cast<size_t>(field))) {
        std::snprintf(
            err, cap,
            "name=\"%s\" is not a field CONFIG_SET writes (numeric profile fields, not PROFILE_SET's; "
            "CONFIG_GET lists them)",
            a.name);
        return false;
      }
      const profile::Field& pf = profile::kFields[field];
      const double v = static_cast<double>(a.value);
      if (!(v >= pf.min && v <= pf.max) ||
          (pf.type == profile::FieldType::I32 && v != static_cast<double>(static_cast<int32_t>(v)))) {
        std::snprintf(err, cap, "%s=%g out of range: valid %g..%g%s", pf.name, v, pf.min, pf.max,
                      pf.type == profile::FieldType::I32 ? " (whole numbers)" : "");
        return false;
      }
      ProfileImage next = ctx.liveProfile();
      if (pf.type == profile::FieldType::I32) {
        next.setI32(static_cast<size_t>(field), static_cast<int32_t>(v));
      } else {
        next.setF32(static_cast<size_t>(field), a.value);
      }
      char why[kReplyTextLen];
      if (!checkProfileImage(next, why, sizeof why)) {
        std::snprintf(err, cap, "%.160s", why);
        return false;
      }
      return true;
    }
    case Precondition::ValidProfile: {
      char why[160];
      if (!checkProfile(profileFrom(f), why, sizeof why, ctx.cascade.params().float_length_m)) {
        std::snprintf(err, cap, "%s", why);
        return false;
      }
      return true;
    }
  }
  return true;
}

}  // namespace fs::espa
