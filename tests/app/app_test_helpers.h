#pragma once
// Shared by the mono_fw tests: run a command and capture its exit status,
// stdout and stderr; query JSON through json_query.py (Python's json parser,
// so the file's syntax is checked too); read ASCII PLY files back.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/core/types.h"

namespace fwslam::test {

struct CommandResult {
  int exit_code = -1;  ///< The program's status; 128 + n when killed by signal n.
  std::string out;     ///< stdout.
  std::string err;     ///< stderr.
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw Error(path + ": cannot write");
}

/// Single-quoted for /bin/sh.
inline std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// A fresh, empty folder under the build's test_data.
inline std::string FreshDir(const std::string& name) {
  const std::string dir = std::string(FWSLAM_TEST_DATA_DIR) + "/app/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs `command` through /bin/sh with stdout and stderr captured in `scratch_dir`.
inline CommandResult RunCommand(const std::string& command, const std::string& scratch_dir) {
  const std::string out_file = scratch_dir + "/command.stdout";
  const std::string err_file = scratch_dir + "/command.stderr";
  const std::string full = command + " >" + ShellQuote(out_file) + " 2>" + ShellQuote(err_file) + " </dev/null";
  const int status = std::system(full.c_str());
  CommandResult result;
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (status != -1 && WIFSIGNALED(status)) result.exit_code = 128 + WTERMSIG(status);
  result.out = ReadText(out_file);
  result.err = ReadText(err_file);
  return result;
}

inline std::string MonoFwCommand(const std::vector<std::string>& args) {
  std::string command = ShellQuote(std::string(FWSLAM_BIN_DIR) + "/mono_fw");
  for (const std::string& arg : args) command += " " + ShellQuote(arg);
  return command;
}

inline std::string VocabularyPath() { return std::string(FWSLAM_SOURCE_DIR) + "/Vocabulary/fw_orb_vocab.bin"; }

/// The values at `paths` in a JSON file, each as compact JSON text. Throws
/// Error when the file is not valid JSON or a path is missing.
inline std::vector<std::string> JsonQuery(const std::string& file, const std::vector<std::string>& paths,
                                          const std::string& scratch_dir) {
  std::string command = "/usr/bin/python3 " +
                        ShellQuote(std::string(FWSLAM_SOURCE_DIR) + "/tests/app/json_query.py") + " " +
                        ShellQuote(file);
  for (const std::string& path : paths) command += " " + ShellQuote(path);
  const CommandResult result = RunCommand(command, scratch_dir);
  if (result.exit_code != 0) throw Error("json_query failed: " + result.err);
  std::vector<std::string> values;
  std::istringstream lines(result.out);
  for (std::string line; std::getline(lines, line);) values.push_back(line);
  if (values.size() != paths.size()) throw Error(file + ": json_query returned the wrong number of values");
  return values;
}

inline double JsonNumber(const std::string& file, const std::string& path, const std::string& scratch_dir) {
  return std::stod(JsonQuery(file, {path}, scratch_dir).at(0));
}

/// Reads an ASCII PLY of x y z vertices; throws Error on a malformed file.
inline std::vector<Vec3> ReadPlyPoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != "ply") throw Error(path + ": no 'ply' magic line");
  if (!std::getline(in, line) || line != "format ascii 1.0") throw Error(path + ": not ASCII PLY 1.0");
  long vertices = -1;
  std::vector<std::string> properties;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream fields(line);
    std::string word;
    fields >> word;
    if (word == "element") {
      std::string name;
      fields >> name >> vertices;
      if (name != "vertex") throw Error(path + ": unexpected element " + name);
    } else if (word == "property") {
      std::string type, name;
      fields >> type >> name;
      properties.push_back(name);
    } else if (word != "comment") {
      throw Error(path + ": unexpected header line '" + line + "'");
    }
  }
  if (line != "end_header") throw Error(path + ": no end_header");
  if (vertices < 0 || properties != std::vector<std::string>{"x", "y", "z"}) {
    throw Error(path + ": header does not declare x y z vertices");
  }
  std::vector<Vec3> points;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    Vec3 p;
    std::string extra;
    if (!(fields >> p.x() >> p.y() >> p.z()) || (fields >> extra)) {
      throw Error(path + ": bad vertex line '" + line + "'");
    }
    points.push_back(p);
  }
  if (static_cast<long>(points.size()) != vertices) {
    throw Error(path + ": header says " + std::to_string(vertices) + " vertices, file has " +
                std::to_string(points.size()));
  }
  return points;
}

inline int CountLines(const std::string& text) {
  int lines = 0;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

}  // namespace fwslam::test
