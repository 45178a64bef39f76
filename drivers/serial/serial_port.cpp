#include "drivers/serial/serial_port.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hapticd::serial {
namespace {

// The one baud table: rates with a termios B-constant; any other goes through termios2.
speed_t standard_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1152000:
      return B1152000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 2500000:
      return B2500000;
    case 3000000:
      return B3000000;
    case 3500000:
      return B3500000;
    case 4000000:
      return B4000000;
    default:
      return B0;
  }
}

}  // namespace

int open_port(const std::string& path, int baud, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": " + std::strerror(errno);
    return -1;
  }
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    *error = path + ": not a terminal (" + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD | CS8;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t sp = standard_speed(baud);
  if (sp != B0) {
    cfsetispeed(&t, sp);
    cfsetospeed(&t, sp);
  }
  if (tcsetattr(fd, TCSANOW, &t) != 0) {
    *error = path + ": cannot configure (" + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  if (sp == B0 && !set_custom_baud(fd, baud)) {
    *error = path + ": baud rate " + std::to_string(baud) + " not supported (" + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  tcflush(fd, TCIOFLUSH);
  return fd;
}

}  // namespace hapticd::serial
