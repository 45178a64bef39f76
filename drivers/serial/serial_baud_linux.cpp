// termios2 lives in the kernel's headers, which clash with glibc's <termios.h>: keep it in its own file.
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include "drivers/serial/serial_port.h"

namespace hapticd::serial {

bool set_custom_baud(int fd, int baud) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
  t.c_cflag |= BOTHER;
  t.c_ispeed = static_cast<speed_t>(baud);
  t.c_ospeed = static_cast<speed_t>(baud);
  return ioctl(fd, TCSETS2, &t) == 0;
}

int get_baud(int fd) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return -1;
  return static_cast<int>(t.c_ospeed);
}

}  // namespace hapticd::serial
