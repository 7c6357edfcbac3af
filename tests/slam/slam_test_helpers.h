#pragma once
// Shared by the end-to-end SLAM tests: run a System over a rendered fw_synth
// sequence and score the trajectory against groundtruth.txt (Sim(3)-aligned
// ATE, Eigen::umeyama), with the path length from meta.json.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/slam/system.h"

namespace fwslam::test {

struct RunOutcome {
  int frames = 0;
  std::vector<StampedPose> trajectory;
  int first_tracked_index = -1;
  int initializations = 0;
  size_t maps = 0;
  size_t keyframes = 0;
  double median_track_ms = 0.0;    ///< Per frame, preprocess + extract + track.
  double median_mapping_ms = 0.0;  ///< Per keyframe.
  int rotation_prior_frames = 0;   ///< Tracked frames that used the stabilizer's rotation prior.
  std::vector<LoopRecord> loops;   ///< Loops closed.
  double median_loop_ms = 0.0;     ///< LoopClosing per keyframe.
  std::vector<ScaleCollapse> scale_collapses;  ///< The scale self-check's findings.
};

inline std::string SequenceDir(const std::string& name) {
  return std::string(FWSLAM_TEST_DATA_DIR) + "/" + name;
}

/// Settings of a rendered sequence with the front-end (stabilizer + enhancer) on or off.
inline SystemSettings SequenceSettings(const std::string& dir, bool frontend, bool deterministic) {
  const Settings settings = LoadSettings(dir + "/camera.yaml");
  SystemSettings out = ToSystemSettings(settings);
  out.system.deterministic = deterministic;
  ApplyDerivedOptions(&out);  // deterministic sets LocalMapping's Ceres threads.
  out.preprocess.stabilizer_enable = frontend;
  out.preprocess.enhancer_enable = frontend;
  return out;
}

/// The project's ORB vocabulary (enables BoW tracking and relocalization).
inline std::string VocabularyPath() { return std::string(FWSLAM_SOURCE_DIR) + "/Vocabulary/fw_orb_vocab.bin"; }

/// Runs the first `max_frames` frames (all when negative), without place
/// recognition unless a vocabulary is given; the frames are stamped at
/// `timestamp_scale` times their times (the trajectory too).
inline RunOutcome RunSequence(const std::string& dir, const SystemSettings& settings, int max_frames = -1,
                              const std::string& vocabulary = "", double timestamp_scale = 1.0) {
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  System system(vocabulary, settings);
  RunOutcome outcome;
  const size_t n =
      max_frames < 0 ? sequence->size() : std::min(sequence->size(), static_cast<size_t>(max_frames));
  for (size_t i = 0; i < n; ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    if (!frame.ok()) throw Error(frame.error);
    system.TrackMonocular(frame.image, timestamp_scale * sequence->timestamp(i));
    ++outcome.frames;
  }
  system.Shutdown();
  outcome.trajectory = system.GetTrajectory();
  for (const TrackedFrame& frame : system.GetTrackedFrames()) {
    if (frame.T_c_w && frame.rotation_prior_used) ++outcome.rotation_prior_frames;
  }
  const SystemSummary summary = system.Summary();
  outcome.first_tracked_index = summary.first_tracked_index;
  outcome.initializations = summary.initializations;
  outcome.maps = summary.maps;
  outcome.keyframes = summary.active_keyframes;
  const StageStatistics& stats = summary.tracking;
  outcome.median_track_ms = stats.Median("preprocess") + stats.Median("extract") + stats.Median("track");
  outcome.median_mapping_ms = summary.mapping.Median("total");
  outcome.loops = summary.loops;
  outcome.scale_collapses = summary.scale_collapses;
  outcome.median_loop_ms = summary.loop_closing.Median("total");
  return outcome;
}

/// Ground-truth camera centres by timestamp (TUM T_w_c lines).
inline std::map<double, Vec3> ReadGroundTruth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::map<double, Vec3> positions;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z;
    fields >> t >> x >> y >> z;
    positions[t] = Vec3(x, y, z);
  }
  return positions;
}

/// Ground-truth camera orientations R_w_c by timestamp (TUM lines, qx qy qz qw).
inline std::map<double, Quat> ReadGroundTruthRotations(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::map<double, Quat> rotations;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z, qx, qy, qz, qw;
    fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
    rotations[t] = Quat(qw, qx, qy, qz).normalized();
  }
  return rotations;
}

/// Ground-truth timestamps match an estimate's within this, seconds.
constexpr double kTruthMatchTolerance_s = 1e-3;

/// The ground-truth entry at time t (within kTruthMatchTolerance_s), or null.
template <typename T>
const T* TruthAt(const std::map<double, T>& truth, double t) {
  const auto it = truth.lower_bound(t - kTruthMatchTolerance_s);
  if (it == truth.end() || std::abs(it->first - t) > kTruthMatchTolerance_s) return nullptr;
  return &it->second;
}

/// RMS, degrees, of the orientation error relative to the first matched
/// frame: angle of (R_gt_0^T R_gt_i)^T (R_est_0^T R_est_i). Independent of the
/// Sim(3) alignment, whose rotation a straight path leaves ill-determined. The
/// REAL camera's flapping rotations must be in the estimate for this to be small.
inline double RelativeRotationErrorDeg(const std::vector<StampedPose>& estimate,
                                       const std::map<double, Quat>& truth) {
  bool have_first = false;
  Mat3 R_est0, R_gt0;
  double sum = 0.0;
  int n = 0;
  for (const StampedPose& pose : estimate) {
    const Quat* q_gt = TruthAt(truth, pose.timestamp);
    if (!q_gt) continue;
    const Mat3 R_est = pose.T_w_c.rotation();
    const Mat3 R_gt = q_gt->toRotationMatrix();
    if (!have_first) {
      R_est0 = R_est;
      R_gt0 = R_gt;
      have_first = true;
    }
    const Mat3 R_error = (R_gt0.transpose() * R_gt).transpose() * (R_est0.transpose() * R_est);
    const double angle = Eigen::AngleAxisd(R_error).angle() * 180.0 / M_PI;
    sum += angle * angle;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : std::numeric_limits<double>::infinity();
}

inline double PathLength(const std::string& meta_json) {
  std::ifstream in(meta_json);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("\"path_length_m\"\\s*:\\s*([-+0-9.eE]+)"))) {
    throw Error(meta_json + ": no path_length_m");
  }
  return std::stod(match[1].str());
}

/// The estimate's camera centres and the ground truth's at the same times
/// (within 1 ms), in the estimate's order (and their timestamps, if asked).
inline void MatchCentres(const std::vector<StampedPose>& estimate, const std::map<double, Vec3>& truth,
                         std::vector<Vec3>* est, std::vector<Vec3>* gt, std::vector<double>* timestamps = nullptr) {
  for (const StampedPose& pose : estimate) {
    const Vec3* c_gt = TruthAt(truth, pose.timestamp);
    if (!c_gt) continue;
    est->push_back(pose.T_w_c.translation());
    gt->push_back(*c_gt);
    if (timestamps) timestamps->push_back(pose.timestamp);
  }
}

/// The Sim(3) (4x4, Eigen::umeyama) that best maps the estimate's camera
/// centres onto the ground truth's; identity with fewer than 3 matches.
inline Eigen::Matrix4d SimilarityAlignment(const std::vector<StampedPose>& estimate,
                                           const std::map<double, Vec3>& truth) {
  std::vector<Vec3> est, gt;
  MatchCentres(estimate, truth, &est, &gt);
  if (est.size() < 3) return Eigen::Matrix4d::Identity();
  Eigen::Matrix3Xd src(3, est.size()), dst(3, gt.size());
  for (size_t i = 0; i < est.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = est[i];
    dst.col(static_cast<Eigen::Index>(i)) = gt[i];
  }
  return Eigen::umeyama(src, dst, true);
}

/// The estimate's camera centres matched to the ground truth's (within 1 ms),
/// mapped by the Sim(3) `S`.
struct AlignedTrajectory {
  std::vector<double> timestamps;
  std::vector<Vec3> aligned;  ///< Estimated centres after the alignment.
  std::vector<Vec3> truth;
};

inline AlignedTrajectory ApplyAlignment(const std::vector<StampedPose>& estimate, const std::map<double, Vec3>& truth,
                                        const Eigen::Matrix4d& S) {
  AlignedTrajectory out;
  std::vector<Vec3> est;
  MatchCentres(estimate, truth, &est, &out.truth, &out.timestamps);
  for (const Vec3& e : est) out.aligned.push_back(S.topLeftCorner<3, 3>() * e + S.topRightCorner<3, 1>());
  return out;
}

/// Aligned onto the ground truth by its own Sim(3) (Umeyama); nothing aligned
/// with fewer than 3 matches.
inline AlignedTrajectory AlignSim3(const std::vector<StampedPose>& estimate, const std::map<double, Vec3>& truth) {
  AlignedTrajectory out = ApplyAlignment(estimate, truth, SimilarityAlignment(estimate, truth));
  if (out.aligned.size() < 3) out.aligned.clear();
  return out;
}

/// RMS of the camera-centre error after applying the Sim(3) `S` (no alignment
/// of its own: e.g. another flight's, to score a flight in a loaded map).
inline double AlignedCentreError(const std::vector<StampedPose>& estimate, const std::map<double, Vec3>& truth,
                                 const Eigen::Matrix4d& S) {
  const AlignedTrajectory a = ApplyAlignment(estimate, truth, S);
  if (a.aligned.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (size_t i = 0; i < a.aligned.size(); ++i) sum += (a.aligned[i] - a.truth[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.aligned.size()));
}

/// RMS of the camera-centre error after the Sim(3) alignment (Umeyama) of the
/// estimate onto the ground truth; timestamps matched within 1 ms.
inline double AbsoluteTrajectoryError(const std::vector<StampedPose>& estimate,
                                      const std::map<double, Vec3>& truth) {
  const AlignedTrajectory a = AlignSim3(estimate, truth);
  if (a.aligned.size() < 3) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (size_t i = 0; i < a.aligned.size(); ++i) sum += (a.aligned[i] - a.truth[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.aligned.size()));
}

/// The scale along the flight (issue #18): after one Sim(3) alignment of the
/// whole trajectory, for every matched frame that has a matched frame
/// `interval_s` later (within 20 ms), the estimated distance between the two
/// over the true one (1 everywhere for a trajectory whose scale holds).
struct ScaleSample {
  double timestamp;
  double ratio;
};

inline std::vector<ScaleSample> ScaleRatios(const std::vector<StampedPose>& estimate,
                                            const std::map<double, Vec3>& truth, double interval_s = 1.0) {
  constexpr double kPairTolerance_s = 0.02;
  const AlignedTrajectory a = AlignSim3(estimate, truth);
  std::vector<ScaleSample> ratios;
  size_t j = 0;
  for (size_t i = 0; i < a.aligned.size(); ++i) {
    while (j < a.timestamps.size() && a.timestamps[j] < a.timestamps[i] + interval_s - kPairTolerance_s) ++j;
    if (j >= a.timestamps.size()) break;
    if (std::abs(a.timestamps[j] - a.timestamps[i] - interval_s) > kPairTolerance_s) continue;
    const double true_distance = (a.truth[j] - a.truth[i]).norm();
    if (true_distance > 0) ratios.push_back({a.timestamps[i], (a.aligned[j] - a.aligned[i]).norm() / true_distance});
  }
  return ratios;
}

}  // namespace fwslam::test
