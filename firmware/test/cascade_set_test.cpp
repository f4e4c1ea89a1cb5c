// CASCADE_SET / CASCADE_GET: the cascade controller's parameters are set at runtime by name, checked
// against each parameter's own range before the ACK, and listed with their ranges as JSON packets.
#include <gtest/gtest.h>

#include <string>

#include "float_common.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using test::FloatRig;
using test::Reply;

class CascadeSetTest : public ::testing::Test {
 protected:
  FloatRig rig;
  void SetUp() override { rig.boot(); }
  bool said(ReplyKind kind, const std::string& text) const {
    for (const Reply& r : rig.all) {
      if (r.kind == kind && r.text == text) return true;
    }
    return false;
  }
  bool listed(const std::string& entry) const {
    for (const Reply& r : rig.all) {
      if (r.kind == ReplyKind::Data && r.text.rfind("{\"type\":\"cascade_params\"", 0) == 0 &&
          r.text.find(entry) != std::string::npos)
        return true;
    }
    return false;
  }
  bool logged(const std::string& prefix) const {
    for (const Reply& r : rig.all) {
      if (r.kind == ReplyKind::Log && r.text.rfind(prefix, 0) == 0) return true;
    }
    return false;
  }
};

TEST_F(CascadeSetTest, ASetParameterIsAcknowledgedAppliedAndListed) {
  rig.command("CASCADE_SET v_max_mps 0.1");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("CASCADE_SET_RECVD"));
  EXPECT_TRUE(logged("cascade v_max_mps=0.1"));
  rig.command("CASCADE_GET");
  rig.run(600);
  EXPECT_TRUE(rig.sawText("CASCADE_GET_RECVD"));
  EXPECT_TRUE(listed("\"v_max_mps\":[0.1,0.01,0.6]"));
}

TEST_F(CascadeSetTest, AnOutOfRangeValueIsRefusedWithItsRangeAndNotAcknowledged) {
  rig.command("CASCADE_SET v_max_mps 3");
  rig.run(600);
  EXPECT_FALSE(rig.sawText("CASCADE_SET_RECVD"));
  bool refused = false;
  for (const Reply& r : rig.all) {
    refused |= r.kind == ReplyKind::Error && r.text.find("refused CASCADE_SET ") == 0 &&
               r.text.find("v_max_mps") != std::string::npos && r.text.find("0.01..0.6") != std::string::npos;
  }
  EXPECT_TRUE(refused);
  rig.command("CASCADE_GET");
  rig.run(600);
  EXPECT_TRUE(listed("\"v_max_mps\":["));
  EXPECT_FALSE(listed("\"v_max_mps\":[3,"));
}

TEST_F(CascadeSetTest, AnUnknownNameIsRefused) {
  rig.command("CASCADE_SET warp_factor 9");
  rig.run(600);
  EXPECT_TRUE(said(ReplyKind::Error,
                   "refused CASCADE_SET name=\"warp_factor\" unknown (CASCADE_GET lists the names)"));
  EXPECT_FALSE(rig.sawText("CASCADE_SET_RECVD"));
}

}  // namespace
}  // namespace fs
