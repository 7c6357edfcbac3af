#include "thread_cpu.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fwslam_bench {
namespace {

/// Run time from schedstat (ns; its first field), else utime + stime of stat
/// (clock ticks, 10 ms resolution).
double ReadCpuSeconds(const std::filesystem::path& task) {
  std::ifstream schedstat(task / "schedstat");
  unsigned long long run_ns = 0;
  if (schedstat >> run_ns) return 1e-9 * static_cast<double>(run_ns);
  std::ifstream stat_file(task / "stat");
  std::string stat((std::istreambuf_iterator<char>(stat_file)), std::istreambuf_iterator<char>());
  // Fields after the parenthesised name (which may hold spaces): state is
  // field 3, utime 14, stime 15.
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int index = 3; fields >> field && index <= 15; ++index) {
    if (index == 14) utime = std::stoull(field);
    if (index == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace

std::map<int, ThreadCpu> ReadThreadCpu() {
  std::map<int, ThreadCpu> threads;
  const int pid = static_cast<int>(getpid());
  std::string process_name;
  std::ifstream process_comm("/proc/self/comm");
  std::getline(process_comm, process_name);
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task", error)) {
    const std::string tid = entry.path().filename().string();
    ThreadCpu thread;
    std::ifstream comm(entry.path() / "comm");
    if (!std::getline(comm, thread.name)) continue;  // Exited meanwhile.
    thread.cpu_s = ReadCpuSeconds(entry.path());
    // Threads nobody named (OpenCV's workers) inherit the process name.
    const int id = std::stoi(tid);
    if (id == pid) {
      thread.name = "caller";
    } else if (thread.name == process_name) {
      thread.name = "unnamed";
    }
    threads[id] = thread;
  }
  return threads;
}

std::map<std::string, double> CpuByName(const std::map<int, ThreadCpu>& before,
                                        const std::map<int, ThreadCpu>& after) {
  std::map<std::string, double> by_name;
  for (const auto& [tid, thread] : after) {
    const auto earlier = before.find(tid);
    const double start = earlier != before.end() && earlier->second.name == thread.name ? earlier->second.cpu_s : 0.0;
    by_name[thread.name] += thread.cpu_s - start;
  }
  return by_name;
}

}  // namespace fwslam_bench
