#include "fwslam/io/trajectory_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "fwslam/core/error.h"
#include "fwslam/core/quoted.h"
#include "fwslam/io/atomic_file.h"

namespace fwslam {
namespace {

constexpr int kTumFields = 8;  // t tx ty tz qx qy qz qw
// A quaternion shorter than this has no direction to normalize.
constexpr double kMinQuaternionNorm = 1e-9;

// strtod over one whitespace-separated token; false unless it is all number.
bool ParseDouble(const std::string& token, double* value) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(token.c_str(), &end);
  return errno == 0 && end == token.c_str() + token.size() && std::isfinite(*value);
}

}  // namespace

std::vector<StampedPose> ReadTumTrajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "cannot open trajectory file");
  std::vector<StampedPose> poses;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_number);
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    std::string token;
    while (fields >> token) tokens.push_back(token);
    if (static_cast<int>(tokens.size()) != kTumFields) {
      ThrowInputError(where, "expected 8 fields 't tx ty tz qx qy qz qw', got " +
                                 std::to_string(tokens.size()));
    }
    double v[kTumFields];
    for (int i = 0; i < kTumFields; ++i) {
      if (!ParseDouble(tokens[i], &v[i])) {
        ThrowInputError(where, "field " + std::to_string(i + 1) + " '" + Quoted(tokens[i]) +
                                   "' is not a finite number");
      }
    }
    Quat q(v[7], v[4], v[5], v[6]);
    // Scaled by its largest component first: the norm of 1e300-sized
    // components would overflow and normalize them to nothing.
    const double largest = q.coeffs().cwiseAbs().maxCoeff();
    const double norm = largest > 0 ? largest * (q.coeffs() / largest).norm() : 0.0;
    if (!(norm >= kMinQuaternionNorm)) ThrowInputError(where, "quaternion has zero norm");
    q.coeffs() /= largest;
    StampedPose pose;
    pose.timestamp = v[0];
    pose.T_w_c = MakeSE3(q, Vec3(v[1], v[2], v[3]));
    poses.push_back(pose);
  }
  return poses;
}

void WriteTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                        const std::string& comment) {
  std::string text;
  if (!comment.empty()) text += "# " + comment + "\n";
  char line[256];
  for (const StampedPose& pose : poses) {
    const Quat q(pose.T_w_c.linear());
    const Vec3& t = pose.T_w_c.translation();
    const int length = std::snprintf(line, sizeof(line), "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                                     pose.timestamp, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    text.append(line, static_cast<size_t>(length));
  }
  WriteFileAtomically(path, text);
}

}  // namespace fwslam
