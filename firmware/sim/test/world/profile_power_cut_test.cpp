// float-sim's profile_power_cut fault (issue 21): ESPA's power goes in the middle of a float-profile
// write on the real code path (CASCADE_SET over ESPB's serial, the FloatApp, the NVS stand-in); the
// rebooted ESPA flies the old profile, and a cut after the whole record flies the new one.
#include <gtest/gtest.h>

#include <string>

#include "world_rig.h"

namespace fs::sim::test {
namespace {

// The STATUS line's hash of the profile ESPA flies ("" before a heartbeat carried one).
std::string cfgOf(WorldRig& rig) {
  rig.waitLine("", 2.0);
  const std::string status = rig.ask("STATUS", "CONNECTED", 5.0);
  const size_t at = status.find(" | CFG ");
  return at == std::string::npos ? "" : status.substr(at + 7, 8);
}

std::string cutAt(double bytes, std::string& old_hash) {
  WorldRig rig("profile-cut");
  EXPECT_NE(rig.waitLine("FLOAT_IDLE", 60.0), "") << "boot and homing";
  EXPECT_EQ(rig.ask("CASCADE_SET float_length_m 0.8", "CASCADE_SET_RECVD", 5.0), "CASCADE_SET_RECVD");
  old_hash = cfgOf(rig);
  const int boots = rig.world().espaBoots();
  rig.world().injectFault({FaultKind::ProfilePowerCut, 0.0, 0.0, bytes});
  rig.send("CASCADE_SET float_length_m 0.9");
  rig.waitLine("FLOAT_IDLE", 60.0);
  EXPECT_EQ(rig.world().espaBoots(), boots + 1) << "the power cut rebooted ESPA";
  return cfgOf(rig);
}

TEST(ProfilePowerCut, ACutWriteLeavesTheOldProfileAndAWholeOneTheNew) {
  std::string old_hash;
  const std::string torn = cutAt(100, old_hash);
  ASSERT_EQ(old_hash.size(), 8u);
  EXPECT_EQ(torn, old_hash) << "cut after 100 of 256 bytes: the old profile flies";
  std::string before;
  const std::string whole = cutAt(256, before);
  EXPECT_EQ(before, old_hash) << "same float, same first profile";
  EXPECT_EQ(whole.size(), 8u);
  EXPECT_NE(whole, old_hash) << "the whole record was written before the power went: the new profile";
}

}  // namespace
}  // namespace fs::sim::test
