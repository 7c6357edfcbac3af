// CPU time of every thread of this process, by thread name, from
// /proc/self/task: the benchmark's account of where a frame's CPU goes
// (front-end stage, extraction stage, tracking, local mapping, OpenCV workers).
#pragma once

#include <map>
#include <string>

namespace fwslam_bench {

/// Per thread id: its name (comm; "caller" for the main thread, "unnamed" for
/// threads that kept the process name, such as OpenCV's workers) and CPU
/// seconds so far. Linux only; empty where /proc is unreadable.
struct ThreadCpu {
  std::string name;
  double cpu_s = 0.0;
};
std::map<int, ThreadCpu> ReadThreadCpu();

/// CPU seconds each thread name used between two snapshots (threads born
/// after the first count from zero), summed over threads of the same name.
std::map<std::string, double> CpuByName(const std::map<int, ThreadCpu>& before,
                                        const std::map<int, ThreadCpu>& after);

}  // namespace fwslam_bench
