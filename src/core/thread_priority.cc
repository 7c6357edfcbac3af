#include "fwslam/core/thread_priority.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

namespace fwslam {

bool LowerCurrentThreadPriority(int increment) {
  if (increment <= 0) return true;
  // On Linux PRIO_PROCESS with a thread id addresses that thread alone.
  const auto thread_id = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, thread_id);
  if (current == -1 && errno != 0) return false;
  return setpriority(PRIO_PROCESS, thread_id, current + increment) == 0;
}

}  // namespace fwslam
