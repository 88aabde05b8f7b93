// notify_listener SOCKET_PATH LOG_FILE: the supervisor's end of systemd's notify protocol for the
// HIL test of dpfw's READY/WATCHDOG/STOPPING (issue 15): binds a datagram socket at SOCKET_PATH
// and appends "<monotonic ms> <message>" per datagram to LOG_FILE (flushed per line) until
// SIGTERM/SIGINT.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <csignal>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int /*sig*/) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: notify_listener SOCKET_PATH LOG_FILE\n");
    return 2;
  }
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (fd < 0 || std::strlen(argv[1]) >= sizeof(a.sun_path)) {
    std::perror("notify_listener: socket");
    return 1;
  }
  std::strncpy(a.sun_path, argv[1], sizeof(a.sun_path) - 1U);
  ::unlink(argv[1]);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    std::perror("notify_listener: bind");
    return 1;
  }
  std::FILE* log = std::fopen(argv[2], "w");
  if (log == nullptr) {
    std::perror("notify_listener: log");
    return 1;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: recv returns EINTR
  (void)sigaction(SIGTERM, &sa, nullptr);
  (void)sigaction(SIGINT, &sa, nullptr);
  char buf[512];
  while (g_stop == 0) {
    const ssize_t n = ::recv(fd, buf, sizeof(buf) - 1U, 0);
    if (n <= 0) {
      continue;
    }
    buf[n] = '\0';
    timespec ts{};
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    std::fprintf(log, "%lld %s\n",
                 static_cast<long long>(ts.tv_sec) * 1000LL + ts.tv_nsec / 1000000L, buf);
    std::fflush(log);
  }
  std::fclose(log);
  ::unlink(argv[1]);
  return 0;
}
