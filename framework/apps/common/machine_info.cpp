// prtlab/apps/common/machine_info.cpp — CPU model and core counts; the repository root.
#include "apps/common/machine_info.h"

#include <filesystem>
#include <fstream>
#include <sys/utsname.h>
#include <thread>

#include "core/parallel.h"

#ifndef PRTLAB_SOURCE_DIR
#define PRTLAB_SOURCE_DIR "."
#endif

namespace prt {

nlohmann::json machine_info() {
  std::string cpu = "unknown";
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("model name", 0) == 0) {
      const size_t c = line.find(':');
      if (c != std::string::npos) cpu = line.substr(line.find_first_not_of(" \t", c + 1));
      break;
    }
  std::string os = "unknown";
  struct utsname u;
  if (uname(&u) == 0) os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return {{"cpu", cpu},
          {"logical_cores", std::thread::hardware_concurrency()},
          {"threads_used", num_threads()},
          {"os", os}};
}

std::string repo_root() {
  std::error_code ec;
  return std::filesystem::is_directory(PRTLAB_SOURCE_DIR, ec) ? PRTLAB_SOURCE_DIR : ".";
}

}  // namespace prt
