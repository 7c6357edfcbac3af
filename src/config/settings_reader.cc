#include "fwslam/config/settings_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>

#include "fwslam/core/error.h"
#include "fwslam/core/quoted.h"

namespace fwslam {
namespace {

std::string Describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string RangeText(double min, double max) {
  std::ostringstream out;
  out << "must be in [" << min << ", " << max << "]";
  return out.str();
}

// What OpenCV's parser found, for a user: its parse errors carry
// "<file>(<line>): <problem>" in func; the rest of its message (OpenCV's
// version, source file and error code, over two lines) means nothing to them.
std::string ParseProblem(const std::string& path, const cv::Exception& e) {
  const std::string prefix = path + "(";
  if (e.code == cv::Error::StsParseError && e.func.rfind(prefix, 0) == 0) {
    const size_t close = e.func.find("): ", prefix.size());
    if (close != std::string::npos) {
      return "line " + e.func.substr(prefix.size(), close - prefix.size()) + ": " + Quoted(e.func.substr(close + 3));
    }
  }
  return Quoted(e.err);
}

}  // namespace

SettingsReader::SettingsReader(const std::string& path) : path_(path) {
  std::ifstream probe(path);
  if (!probe) ThrowInputError(path, "cannot open settings file");
  if (probe.peek() == std::ifstream::traits_type::eof()) ThrowInputError(path, "the settings file is empty");
  try {
    storage_.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    ThrowInputError(path, "not a valid OpenCV YAML settings file (" + ParseProblem(path, e) + ")");
  } catch (const std::exception& e) {
    // OpenCV 4.6's parser itself breaks on some malformed files (a key
    // without a name makes it size a string from a negative length).
    ThrowInputError(path, "not a valid OpenCV YAML settings file (OpenCV's parser failed on it: " +
                              Quoted(e.what()) + ")");
  }
  if (!storage_.isOpened()) ThrowInputError(path, "not a valid OpenCV YAML settings file");
  // Keys live in the top-level map; a file that is one list or one value has none.
  if (!storage_.root().isMap()) ThrowInputError(path, "not a settings file: its top level is not a map of keys");
}

bool SettingsReader::Has(const std::string& key) const {
  return !storage_[key].empty() && !storage_[key].isNone();
}

cv::FileNode SettingsReader::Node(const std::string& key) {
  consumed_.insert(key);
  return storage_[key];
}

bool SettingsReader::Read(const std::string& key, double* value, double min, double max) {
  if (!Has(key)) return false;
  const cv::FileNode node = Node(key);
  if (!node.isReal() && !node.isInt()) {
    AddError(key, "expected a number");
    return false;
  }
  const double read = node.real();
  if (!std::isfinite(read) || read < min || read > max) {
    AddError(key, "value " + Describe(read) + " " + RangeText(min, max));
    return false;
  }
  *value = read;
  return true;
}

bool SettingsReader::Read(const std::string& key, int* value, int min, int max) {
  if (!Has(key)) return false;
  const cv::FileNode node = Node(key);
  double read = 0;
  if (node.isInt()) {
    read = static_cast<int>(node);
  } else if (node.isReal() && std::floor(node.real()) == node.real()) {
    read = node.real();
  } else {
    AddError(key, "expected an integer");
    return false;
  }
  if (read < min || read > max) {
    AddError(key, "value " + Describe(read) + " " + RangeText(min, max));
    return false;
  }
  *value = static_cast<int>(read);
  return true;
}

bool SettingsReader::Read(const std::string& key, size_t* value) {
  if (!Has(key)) return false;
  const cv::FileNode node = Node(key);
  double read = -1;
  if (node.isInt()) {
    read = static_cast<int>(node);
  } else if (node.isReal() && std::floor(node.real()) == node.real()) {
    read = node.real();
  }
  if (!(read >= 0 && read <= static_cast<double>(std::numeric_limits<int>::max()))) {
    AddError(key, "expected a non-negative integer");
    return false;
  }
  *value = static_cast<size_t>(read);
  return true;
}

bool SettingsReader::Read(const std::string& key, float* value) {
  double read = 0;
  if (!Read(key, &read)) return false;
  *value = static_cast<float>(read);
  return true;
}

bool SettingsReader::Read(const std::string& key, bool* value) {
  if (!Has(key)) return false;
  const cv::FileNode node = Node(key);
  if (node.isInt()) {
    const int read = static_cast<int>(node);
    if (read == 0 || read == 1) {
      *value = read == 1;
      return true;
    }
  } else if (node.isString()) {
    std::string text = static_cast<std::string>(node);
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (text == "true" || text == "false") {
      *value = text == "true";
      return true;
    }
  }
  AddError(key, "expected a boolean (0/1 or true/false)");
  return false;
}

bool SettingsReader::Read(const std::string& key, std::string* value,
                          const std::set<std::string>& allowed) {
  if (!Has(key)) return false;
  const cv::FileNode node = Node(key);
  if (!node.isString()) {
    AddError(key, "expected a string");
    return false;
  }
  const std::string read = static_cast<std::string>(node);
  if (!allowed.empty() && !allowed.count(read)) {
    std::string options;
    for (const auto& option : allowed) options += (options.empty() ? "" : ", ") + option;
    AddError(key, "value '" + Quoted(read) + "' is not one of: " + options);
    return false;
  }
  *value = read;
  return true;
}

bool SettingsReader::Read(const std::string& key, std::vector<double>* values) {
  if (!Has(key)) return false;
  const cv::FileNode node = Node(key);
  std::vector<double> read;
  if (node.isSeq()) {
    for (const auto& element : node) {
      if (!element.isReal() && !element.isInt()) {
        AddError(key, "expected a list of numbers");
        return false;
      }
      read.push_back(element.real());
    }
  } else if (node.isMap()) {
    cv::Mat matrix;
    try {
      node >> matrix;
    } catch (const cv::Exception&) {
      matrix.release();
    }
    if (matrix.empty()) {
      AddError(key, "expected a list of numbers or an OpenCV matrix");
      return false;
    }
    matrix.convertTo(matrix, CV_64F);
    read.assign(matrix.begin<double>(), matrix.end<double>());
  } else {
    AddError(key, "expected a list of numbers");
    return false;
  }
  *values = read;
  return true;
}

void SettingsReader::IgnorePrefix(const std::string& prefix) {
  for (const auto& key : storage_.root().keys()) {
    if (key.rfind(prefix, 0) == 0) consumed_.insert(key);
  }
}

void SettingsReader::AddError(const std::string& key, const std::string& problem) {
  errors_.push_back("key '" + key + "': " + problem);
}

void SettingsReader::InsertError(size_t index, const std::string& key, const std::string& problem) {
  const size_t at = index < errors_.size() ? index : errors_.size();
  errors_.insert(errors_.begin() + static_cast<std::ptrdiff_t>(at), "key '" + key + "': " + problem);
}

void SettingsReader::ThrowIfErrors() const {
  if (errors_.empty()) return;
  std::string message;
  for (const auto& error : errors_) message += (message.empty() ? "" : "; ") + error;
  ThrowInputError(path_, message);
}

std::vector<std::string> SettingsReader::UnknownKeys() const {
  std::vector<std::string> unknown;
  for (const auto& key : storage_.root().keys()) {
    if (!consumed_.count(key)) unknown.push_back(key);
  }
  return unknown;
}

}  // namespace fwslam
