#include "plantshadow/core/log.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(Redact, HidesPasswordsInUrisQueriesAndHeaders) {
  EXPECT_EQ(Redact("vapix://root:s3cret@10.0.0.5:80"), "vapix://root:***@10.0.0.5:80");
  EXPECT_EQ(Redact("GET /x?user=a&password=hunter2&b=1"), "GET /x?user=a&password=***&b=1");
  EXPECT_EQ(Redact("Authorization: Digest username=\"root\", response=\"ab\""), "Authorization: ***");
  EXPECT_EQ(Redact("onvif://admin@127.0.0.1:8080/onvif/device_service"),
            "onvif://admin@127.0.0.1:8080/onvif/device_service");
}

}  // namespace
}  // namespace plantshadow
