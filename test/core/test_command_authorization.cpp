// The hand-over rule of the drive's commands (core/hardware/command_authorization.h, issue 19): the stand-in takes
// them, and gives them back, only while the drive is disabled with no enable pending; nobody else may take them;
// the owner reclaims them after a stand-in that died (once the drive is disabled).
#include <gtest/gtest.h>

#include "active_yoke/core/hardware/command_authorization.h"

namespace ay = active_yoke;

namespace {
const ay::DriveView kDisabled{ay::DriveState::kDisabled, false};
const ay::DriveView kEnabled{ay::DriveState::kEnabled, false};
const ay::DriveView kFault{ay::DriveState::kFault, false};
const ay::DriveView kEnablePending{ay::DriveState::kDisabled, true};
}  // namespace

TEST(CommandAuthorization, TheStandInTakesTheCommandsOnlyWhileTheDriveIsDisabledWithNoEnablePending) {
  ay::CommandAuthorization a("/pilot/controller", "/pilot/identify");
  EXPECT_EQ(a.holder(), "/pilot/controller");
  for (const ay::DriveView& d : {kEnabled, kFault, kEnablePending}) {
    const auto why = a.handOver("/pilot/identify", d);
    ASSERT_TRUE(why.has_value());
    EXPECT_NE(why->find("refused"), std::string::npos) << *why;
    EXPECT_EQ(a.holder(), "/pilot/controller");
  }
  EXPECT_NE(a.handOver("/pilot/identify", kEnabled)->find("the drive is enabled"), std::string::npos);
  EXPECT_NE(a.handOver("/pilot/identify", kEnablePending)->find("an enable request is pending"), std::string::npos);
  EXPECT_FALSE(a.handOver("/pilot/identify", kDisabled).has_value());
  EXPECT_TRUE(a.standInHolds());
  EXPECT_EQ(a.holder(), "/pilot/identify");
  // Asking again while holding is no change, whatever the drive does (the stand-in enabled it meanwhile).
  EXPECT_FALSE(a.handOver("/pilot/identify", kEnabled).has_value());
  EXPECT_EQ(a.holder(), "/pilot/identify");
}

TEST(CommandAuthorization, NobodyButTheConfiguredStandInMayTakeThem) {
  ay::CommandAuthorization a("/pilot/controller", "/pilot/identify");
  const auto why = a.handOver("/copilot/identify", kDisabled);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("only '/pilot/identify'"), std::string::npos) << *why;
  EXPECT_FALSE(a.standInHolds());
  ay::CommandAuthorization none("/pilot/controller", "");
  const auto no = none.handOver("/pilot/identify", kDisabled);
  ASSERT_TRUE(no.has_value());
  EXPECT_NE(no->find("no stand-in is configured"), std::string::npos) << *no;
  EXPECT_EQ(none.holder(), "/pilot/controller");
}

TEST(CommandAuthorization, TheyComeBackOnlyWhileTheDriveIsDisabledAndTheOwnerMayReclaimThem) {
  ay::CommandAuthorization a("/pilot/controller", "/pilot/identify");
  ASSERT_FALSE(a.handOver("/pilot/identify", kDisabled).has_value());
  // The stand-in enabled the drive: no hand-back while torque can flow.
  const auto why = a.handBack("/pilot/identify", kEnabled);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("the drive is enabled"), std::string::npos) << *why;
  EXPECT_EQ(a.holder(), "/pilot/identify");
  EXPECT_TRUE(a.handBack("/pilot/identify", kEnablePending).has_value());
  // A third party may not move them.
  EXPECT_TRUE(a.handBack("/copilot/controller", kDisabled).has_value());
  EXPECT_EQ(a.holder(), "/pilot/identify");
  EXPECT_FALSE(a.handBack("/pilot/identify", kDisabled).has_value());
  EXPECT_EQ(a.holder(), "/pilot/controller");
  EXPECT_FALSE(a.handBack("/pilot/controller", kEnabled).has_value());  // already the owner's: no change
  // The stand-in died holding them; the monitor's deadline tripped the drive; the owner reclaims them.
  ASSERT_FALSE(a.handOver("/pilot/identify", kDisabled).has_value());
  EXPECT_TRUE(a.handBack("/pilot/controller", kFault).has_value());
  EXPECT_FALSE(a.handBack("/pilot/controller", kDisabled).has_value());
  EXPECT_EQ(a.holder(), "/pilot/controller");
}
