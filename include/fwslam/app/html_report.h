#pragma once
// report.html of a run folder: mono_fw runs scripts/report.py (matplotlib,
// Debian's /usr/bin/python3) on the folder it has just written, so the one
// implementation serves both the automatic report and a user remaking it
// (report.py RUN_DIR --gt FILE). Plotting stays in Python, where matplotlib
// is; every figure it plots comes from stats.json and the trajectories.

#include <string>
#include <vector>

namespace fwslam {

struct HtmlReportResult {
  enum class Status {
    kWritten,      ///< report.html is there.
    kUnavailable,  ///< No Python or no matplotlib here: nothing written, not an error of the run.
    kFailed,       ///< The script failed: `message` says why.
  };
  Status status = Status::kFailed;
  std::string message;  ///< One line (the script's last line on stderr, or why it did not start).
};

/// Runs `python` `script` `run_dir` `extra_args`... and waits for it.
HtmlReportResult WriteHtmlReport(const std::string& python, const std::string& script, const std::string& run_dir,
                                 const std::vector<std::string>& extra_args);

/// The exit status report.py gives when numpy or matplotlib cannot be imported.
constexpr int kReportMissingModules = 3;

}  // namespace fwslam
