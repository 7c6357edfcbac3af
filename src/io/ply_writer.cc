#include "fwslam/io/ply_writer.h"

#include <sstream>

#include "fwslam/core/error.h"
#include "fwslam/io/atomic_file.h"

namespace fwslam {
namespace {

// Significant digits that make every double read back to the same bits.
constexpr int kDoubleDigits = 17;

}  // namespace

void WritePointCloudPly(const std::string& path, const std::vector<Vec3>& points,
                        const std::string& comment) {
  if (comment.find('\n') != std::string::npos) ThrowInputError(path, "PLY comment must be one line");
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) ThrowInputError(path, "point " + std::to_string(i) + " is not finite");
  }
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\n";
  if (!comment.empty()) out << "comment " << comment << '\n';
  out << "element vertex " << points.size() << '\n'
      << "property double x\nproperty double y\nproperty double z\nend_header\n";
  out.precision(kDoubleDigits);
  for (const Vec3& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  WriteFileAtomically(path, out.str());
}

}  // namespace fwslam
