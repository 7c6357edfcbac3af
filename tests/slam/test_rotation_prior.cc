// The stabilizer's measured inter-frame rotation as the tracker's rotation
// prior (System.useStabilizerRotationPrior): on a flapping flight it must
// measure the real camera's inter-frame rotation much better than a
// constant-velocity model would, and Tracking must actually use it on the
// tracked frames.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fwslam/preprocess/preprocessor.h"
#include "fwslam/slam/stabilizer_rotation.h"
#include "slam_test_helpers.h"

namespace fwslam::test {
namespace {

double AngleDeg(const Mat3& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

/// The ground-truth orientation R_w_c at t; throws when there is none.
Mat3 TruthRotationAt(const std::map<double, Quat>& truth, double t) {
  const Quat* q = TruthAt(truth, t);
  if (!q) throw Error("no ground truth at t=" + std::to_string(t));
  return q->toRotationMatrix();
}

TEST(StabilizerRotationPrior, ConvertsBetweenRealAndVirtualFrames) {
  const Mat3 R_real_prev_w = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Mat3 R_real_cur_w = Eigen::AngleAxisd(0.05, Vec3(0, 1, 0)).toRotationMatrix() * R_real_prev_w;
  const Mat3 R_vr_prev = Eigen::AngleAxisd(0.02, Vec3(1, 0, 0)).toRotationMatrix();
  const Mat3 R_vr_cur = Eigen::AngleAxisd(-0.03, Vec3(0, 0, 1)).toRotationMatrix();
  const Mat3 expected = (R_vr_cur * R_real_cur_w) * (R_vr_prev * R_real_prev_w).transpose();
  const Mat3 got = VirtualInterFrameRotation(R_vr_cur, R_real_cur_w * R_real_prev_w.transpose(), R_vr_prev);
  EXPECT_LT(AngleDeg(got.transpose() * expected), 1e-9);
}

// In the REAL camera's frame, where flapping reverses the pitch rate every
// half wing beat, the stabilizer's fit must beat the constant-velocity model
// by far. In the virtual frame the stabilized motion is smooth and both are
// close (printed, not asserted: the prior's effect on ATE is small there).
TEST(StabilizerRotationPrior, MeasuresFlappingRotationBetterThanConstantVelocity) {
  const std::string dir = SequenceDir("straight_flap8");
  const SystemSettings settings = SequenceSettings(dir, true, true);
  const std::map<double, Quat> truth = ReadGroundTruthRotations(dir + "/groundtruth.txt");
  const std::unique_ptr<ImageSequence> sequence = ImageSequence::Open(dir, settings.fps);
  Preprocessor preprocessor(settings.preprocess, *settings.camera, settings.fps);
  std::vector<PreprocessedFrame> frames;
  for (size_t i = 0; i < sequence->size(); ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    if (auto ready = preprocessor.Push(sequence->timestamp(i), frame.image)) frames.push_back(std::move(*ready));
  }
  for (PreprocessedFrame& frame : preprocessor.Flush()) frames.push_back(std::move(frame));
  std::vector<Mat3> R_real_w, R_virtual_w;  // Ground truth; R_v_w = R_virtual_real R_real_w.
  for (const PreprocessedFrame& frame : frames) {
    R_real_w.push_back(TruthRotationAt(truth, frame.timestamp).transpose());
    R_virtual_w.push_back(frame.R_virtual_real * R_real_w.back());
  }
  struct Errors {
    double measured_sq = 0, velocity_sq = 0;
    void Add(const Mat3& measured, const Mat3& velocity, const Mat3& truth) {
      measured_sq += std::pow(AngleDeg(measured.transpose() * truth), 2);
      velocity_sq += std::pow(AngleDeg(velocity.transpose() * truth), 2);
    }
  } real, virtual_camera;
  int count = 0, valid = 0;
  for (size_t i = 2; i < frames.size(); ++i) {
    ++count;
    if (!frames[i].diagnostics.rotation_valid) continue;
    ++valid;
    const Mat3& R_measured = frames[i].diagnostics.R_cur_prev;
    real.Add(R_measured, R_real_w[i - 1] * R_real_w[i - 2].transpose(), R_real_w[i] * R_real_w[i - 1].transpose());
    virtual_camera.Add(VirtualInterFrameRotation(frames[i].R_virtual_real, R_measured, frames[i - 1].R_virtual_real),
                       R_virtual_w[i - 1] * R_virtual_w[i - 2].transpose(),
                       R_virtual_w[i] * R_virtual_w[i - 1].transpose());
  }
  ASSERT_GT(valid, 0);
  const auto rms = [valid](double sum_sq) { return std::sqrt(sum_sq / valid); };
  std::printf("straight_flap8: %d/%d frames with a valid fit; inter-frame rotation error RMS, measured vs constant "
              "velocity (from the true previous motion): real camera %.3f vs %.3f deg, virtual camera %.3f vs %.3f deg\n",
              valid, count, rms(real.measured_sq), rms(real.velocity_sq), rms(virtual_camera.measured_sq),
              rms(virtual_camera.velocity_sq));
  EXPECT_GE(valid, 0.95 * count);
  EXPECT_LT(rms(real.measured_sq), 0.5 * rms(real.velocity_sq));
  EXPECT_LT(rms(real.measured_sq), 0.3);
}

TEST(StabilizerRotationPrior, TrackingUsesItOnTrackedFrames) {
  const std::string dir = SequenceDir("straight_flap8");
  constexpr int kFrames = 120;
  SystemSettings settings = SequenceSettings(dir, true, true);
  const RunOutcome on = RunSequence(dir, settings, kFrames);
  settings.system.use_stabilizer_rotation_prior = false;
  const RunOutcome off = RunSequence(dir, settings, kFrames);
  std::printf("straight_flap8, %d frames: rotation prior on: %d/%zu tracked frames used it, tracked %zu; "
              "off: %d used, tracked %zu\n",
              kFrames, on.rotation_prior_frames, on.trajectory.size(), on.trajectory.size(),
              off.rotation_prior_frames, off.trajectory.size());
  EXPECT_GE(on.rotation_prior_frames, 0.9 * static_cast<double>(on.trajectory.size()));
  EXPECT_EQ(off.rotation_prior_frames, 0);
  EXPECT_GE(on.trajectory.size(), 0.95 * kFrames);
}

}  // namespace
}  // namespace fwslam::test
