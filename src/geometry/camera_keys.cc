#include "fwslam/geometry/camera_keys.h"

#include <limits>

namespace fwslam {

bool CameraKeys::ReportWrongKeyStyle(const std::string& name, bool required) {
  const std::string key = prefix_ + name;
  const std::string other = (prefix_ == "Camera1." ? "Camera." : "Camera1.") + name;
  if (source_.Has(key) || !source_.Has(other)) return false;
  source_.Ignore(other);
  const std::string missing = required ? "required key is missing" : "missing";
  source_.AddError(key, prefix_ == "Camera1."
                            ? missing + " (the file has '" + other +
                                  "', but File.version \"1.0\" files use Camera1.*)"
                            : missing + " (the file has '" + other + "', which needs File.version: \"1.0\")");
  return true;
}

bool CameraKeys::ReadRequired(const std::string& name, double* value, double min, double max) {
  if (ReportWrongKeyStyle(name, true)) return false;
  if (!Has(name)) {
    source_.AddError(prefix_ + name, "required key is missing");
    return false;
  }
  return source_.Read(prefix_ + name, value, min, max);
}

bool CameraKeys::ReadOptional(const std::string& name, double* value) {
  if (ReportWrongKeyStyle(name, false)) return false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return source_.Read(prefix_ + name, value, -kInf, kInf);
}

void CameraKeys::ReadGroup(const std::vector<std::string>& names, const std::vector<double*>& values) {
  bool wrong_style = false;
  for (const auto& name : names) wrong_style = ReportWrongKeyStyle(name, false) || wrong_style;
  if (wrong_style) return;
  std::string present;
  for (const auto& name : names) {
    if (Has(name)) present += (present.empty() ? "" : ", ") + prefix_ + name;
  }
  if (present.empty()) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string key = prefix_ + names[i];
    if (!Has(names[i])) {
      source_.AddError(key, "missing while other distortion coefficients are given (" + present + ")");
    } else {
      source_.Read(key, values[i], -kInf, kInf);
    }
  }
}

}  // namespace fwslam
