// dpfw-keygen: makes the control bus's keys (issue 16) on the ship, never in the repository.
//
//   dpfw-keygen [--dir DIR] [--force]
//
// Writes DIR/operator.key (the panel's: dpctl, the operator station, and dpfw, which verifies)
// and DIR/dpfw.key (dpfw's: dpfw, and the thruster drives, which verify), 128 random bits each
// from the kernel (getrandom), mode 0600, in DIR (default /etc/dpfw/keys, created with mode
// 0700). An existing key is kept (nodes already share it) unless --force replaces both. Copy
// each key to the nodes that need it over a trusted channel. Exit 0 when both keys are in
// place, 1 on a failure (named), 2 on a usage error.
#include <sys/stat.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "firmware/security/key_file.hpp"

int main(int argc, char** argv) {
  const char* dir = dp::security::kDefaultKeyDir;
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--dir") == 0 && i + 1 < argc) {
      dir = argv[++i];
    } else if (std::strcmp(argv[i], "--force") == 0) {
      force = true;
    } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf("usage: dpfw-keygen [--dir DIR] [--force]\n");
      return 0;
    } else {
      std::fprintf(stderr,
                   "dpfw-keygen: unknown argument '%s'\nusage: dpfw-keygen [--dir DIR] [--force]\n",
                   argv[i]);
      return 2;
    }
  }
  if (::mkdir(dir, 0700) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "dpfw-keygen: cannot create %s: %s\n", dir, std::strerror(errno));
    return 1;
  }
  for (const char* name : {dp::security::kOperatorKeyName, dp::security::kDpfwKeyName}) {
    std::array<char, 512> path{};
    if (!dp::security::key_path(dir, name, path.data(), path.size())) {
      std::fprintf(stderr, "dpfw-keygen: path too long: %s\n", dir);
      return 1;
    }
    dp::security::KeyFileError why{};
    if (dp::security::generate_key_file(path.data(), force, why) == dp::Status::kOk) {
      std::printf("dpfw-keygen: wrote %s (mode 0600)\n", path.data());
      continue;
    }
    if (why == dp::security::KeyFileError::kExists) {
      dp::security::AuthKey k{};
      if (dp::security::load_key_file(path.data(), k, why) != dp::Status::kOk) {
        std::fprintf(stderr, "dpfw-keygen: %s exists but %s\n", path.data(),
                     dp::security::to_string(why));
        return 1;
      }
      std::printf("dpfw-keygen: kept %s\n", path.data());
      continue;
    }
    std::fprintf(stderr, "dpfw-keygen: %s %s\n", path.data(), dp::security::to_string(why));
    return 1;
  }
  return 0;
}
