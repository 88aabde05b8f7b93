#include "hal/base/status.hpp"

#include <gtest/gtest.h>

#include <string_view>

namespace {

TEST(Status, EveryValueHasADistinctName) {
  using dp::Status;
  const Status all[] = {Status::kOk,
                        Status::kWouldBlock,
                        Status::kInvalidArgument,
                        Status::kNotInitialised,
                        Status::kCapacityExceeded,
                        Status::kDeadlineExpired,
                        Status::kIoError,
                        Status::kBusOff,
                        Status::kNotFinite,
                        Status::kTimeout};
  for (const Status a : all) {
    EXPECT_NE(std::string_view(dp::to_string(a)), "unknown");
    for (const Status b : all) {
      if (a != b) {
        EXPECT_NE(std::string_view(dp::to_string(a)), std::string_view(dp::to_string(b)));
      }
    }
  }
}

TEST(Status, OkIsOnlyOk) {
  EXPECT_TRUE(dp::ok(dp::Status::kOk));
  EXPECT_FALSE(dp::ok(dp::Status::kWouldBlock));
  EXPECT_FALSE(dp::ok(dp::Status::kIoError));
}

}  // namespace
