#include "fwslam/app/html_report.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace fwslam {
namespace {

/// The last non-empty line of a file (the script's error message).
std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace

HtmlReportResult WriteHtmlReport(const std::string& python, const std::string& script, const std::string& run_dir,
                                 const std::vector<std::string>& extra_args) {
  HtmlReportResult result;
  if (access(python.c_str(), X_OK) != 0) {
    result.status = HtmlReportResult::Status::kUnavailable;
    result.message = python + " not found";
    return result;
  }
  if (access(script.c_str(), R_OK) != 0) {
    result.status = HtmlReportResult::Status::kFailed;
    result.message = script + ": cannot read the report script";
    return result;
  }
  const std::string errors = (std::filesystem::path(run_dir) / ".report.stderr").string();
  std::vector<std::string> args = {python, script, run_dir};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    result.message = python + ": cannot start (" + std::strerror(spawned) + ")";
    return result;
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string last = LastLine(errors);
  std::error_code ignored;
  std::filesystem::remove(errors, ignored);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    result.status = HtmlReportResult::Status::kWritten;
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kReportMissingModules) {
    result.status = HtmlReportResult::Status::kUnavailable;
    result.message = last.empty() ? "matplotlib missing" : last;
  } else {
    result.message = last.empty() ? script + " failed" : last;
  }
  return result;
}

}  // namespace fwslam
