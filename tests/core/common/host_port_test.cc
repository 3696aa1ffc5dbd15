#include "core/common/host_port.h"

#include <gtest/gtest.h>

namespace exomap::core {
namespace {

TEST(HostPortTest, ReadsThePortAfterTheLastColon) {
  EXPECT_EQ(PortOf("127.0.0.1:50051"), 50051);
  EXPECT_EQ(PortOf("[::1]:0"), 0);
  EXPECT_EQ(PortOf("localhost:65535"), 65535);
}

TEST(HostPortTest, RefusesWhatIsNotAPortWithoutThrowing) {
  for (const char* bad : {"127.0.0.1", ":50051", "host:", "host:65536", "host:-1", "host:5x",
                          "host:99999999999999999999", "host:+80"}) {
    EXPECT_EQ(PortOf(bad), std::nullopt) << bad;
  }
}

}  // namespace
}  // namespace exomap::core
