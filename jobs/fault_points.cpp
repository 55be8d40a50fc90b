#include "jobs/fault_points.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace ballast::jobs {

void fault_point(const char* name) {
  static const char* const armed = std::getenv("BALLAST_FAULT");
  if (armed && std::strcmp(armed, name) == 0) ::kill(::getpid(), SIGKILL);
}

}  // namespace ballast::jobs
