// The one PATH@BAUD rule of the glove, the servo board and the command line.
#include "engine/core/serial_spec.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace hapticd {
namespace {

TEST(SerialSpec, PathAndBaudWithOrWithoutThePrefix) {
  const SerialTarget t = parse_serial_target("serial:/dev/ttyUSB0@57600", 500000);
  EXPECT_EQ(t.path, "/dev/ttyUSB0");
  EXPECT_EQ(t.baud, 57600);
  EXPECT_EQ(parse_serial_target("/dev/ttyACM1", 115200).baud, 115200);
  EXPECT_EQ(parse_serial_target("/dev/ttyACM1", 115200).path, "/dev/ttyACM1");
  EXPECT_EQ(parse_serial_target("/dev/x@333333", 1).baud, 333333);                  // non-standard: termios2 at open
  EXPECT_EQ(parse_serial_target("/dev/by-id/a@b@9600", 1).path, "/dev/by-id/a@b");  // the last @ splits
}

TEST(SerialSpec, OneLimitForEveryDriver) {
  EXPECT_EQ(parse_serial_target("p@300", 1).baud, kMinSerialBaud);
  EXPECT_EQ(parse_serial_target("p@12000000", 1).baud, kMaxSerialBaud);
  EXPECT_THROW(parse_serial_target("p@299", 1), InputError);
  EXPECT_THROW(parse_serial_target("p@12000001", 1), InputError);
  EXPECT_THROW(parse_serial_target("p@fast", 1), InputError);
  EXPECT_THROW(parse_serial_target("p@", 1), InputError);
  EXPECT_THROW(parse_serial_target("p@-9600", 1), InputError);
  EXPECT_THROW(parse_serial_target("p@9600x", 1), InputError);
  EXPECT_THROW(parse_serial_target("serial:", 1), InputError);
  EXPECT_THROW(parse_serial_target("serial:@9600", 1), InputError);
}

}  // namespace
}  // namespace hapticd
