// Auto Mode's state beside its setting: the link-loss watch and whether this arming has flown its
// mission (one per arming; SWITCH_AUTO_MODE on and CLEAR_SD re-arm it).
#pragma once

#include "link_watch.h"

namespace fs::espa {

struct AutoMode {
  LinkWatch link_watch;
  bool mission_done = false;
};

}  // namespace fs::espa
