#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/synth/synth_renderer.h"

namespace fwslam {
namespace {

// A small scene (short path, narrow ground margin) so each test builds fast.
SynthOptions SmallOptions() {
  SynthOptions o;
  o.preset = "straight";
  o.seconds = 2.0;
  o.ground_margin_m = 130.0;  // covers the farthest marker (~110 m ahead)
  o.seed = 5;
  return o;
}

// Intensity-weighted centroid of |a - b| in a window around `guess`.
Vec2 DifferenceCentroid(const cv::Mat& a, const cv::Mat& b, const Vec2& guess, int half_window) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat grey;
  cv::transform(diff, grey, cv::Matx13f(1, 1, 1));
  grey.convertTo(grey, CV_32F);
  const cv::Rect window = cv::Rect(static_cast<int>(guess.x()) - half_window, static_cast<int>(guess.y()) - half_window,
                                   2 * half_window + 1, 2 * half_window + 1) &
                          cv::Rect(0, 0, a.cols, a.rows);
  double peak = 0;
  cv::minMaxLoc(grey(window), nullptr, &peak);
  double sw = 0, sx = 0, sy = 0;
  for (int y = window.y; y < window.br().y; ++y) {
    for (int x = window.x; x < window.br().x; ++x) {
      const double w = grey.at<float>(y, x) - 0.1 * peak;
      if (w <= 0) continue;
      sw += w, sx += w * x, sy += w * y;
    }
  }
  EXPECT_GT(sw, 0);
  return {sx / sw, sy / sw};
}

struct MarkerCase {
  Vec3 point_w;
  Vec2 expected_px;
};

// Markers on the ground (painted into the ground texture) and floating discs
// facing the camera (drawn as faces), at pixels spread over the image, the
// corners included (where the lens distortion moves points by ~10 px).
std::vector<MarkerCase> PlaceMarkers(SynthOptions* o, double t) {
  const SynthTrajectory trajectory(*o);
  const SE3 T_w_c = trajectory.TruePose(t);
  const PinholeRadTanCamera camera = MakeSynthCamera(*o);
  std::vector<MarkerCase> cases;
  const Vec2 ground_pixels[] = {{320, 180}, {60, 330}, {590, 320}, {70, 80}, {560, 60}, {300, 40}};
  for (const Vec2& px : ground_pixels) {
    const Vec3 ray = T_w_c.linear() * camera.Unproject(px);
    const Vec3 X = T_w_c.translation() - ray * (T_w_c.translation().z() / ray.z());
    o->markers.push_back({Vec3(X.x(), X.y(), 0.0), Vec3::UnitZ(), 0.5});
    cases.push_back({Vec3(X.x(), X.y(), 0.0), Vec2::Zero()});
  }
  const std::pair<Vec2, double> air_pixels[] = {{{420, 150}, 30.0}, {{120, 250}, 18.0}, {{600, 200}, 25.0}};
  for (const auto& [px, depth] : air_pixels) {
    const Vec3 X = T_w_c * (camera.Unproject(px) * depth);
    o->markers.push_back({X, T_w_c.translation() - X, 0.3});
    cases.push_back({X, Vec2::Zero()});
  }
  for (MarkerCase& c : cases) c.expected_px = camera.Project(T_w_c.inverse() * c.point_w);
  return cases;
}

TEST(SynthRender, GroundTruthMatchesPixels) {
  SynthOptions o = SmallOptions();
  o.building_density = o.tree_density = o.pole_density = 0;  // nothing occludes the markers
  o.noise_read_dn = o.noise_shot_gain = 0;
  const int frame = 15;
  const double t = frame / o.fps;
  SynthOptions with = o;
  const std::vector<MarkerCase> cases = PlaceMarkers(&with, t);
  const SynthRenderer plain(o), marked(with);
  const SE3 T_w_c = plain.Trajectory().TruePose(t);
  // Instantaneous views, then full frames (motion blur, vignetting, gain).
  const cv::Mat view_a = marked.RenderView(T_w_c, t), view_b = plain.RenderView(T_w_c, t);
  int subexposures = 0;
  const cv::Mat frame_a = marked.RenderFrame(frame, &subexposures), frame_b = plain.RenderFrame(frame);
  EXPECT_GT(subexposures, 1);
  double worst_view = 0, worst_frame = 0;
  for (const MarkerCase& c : cases) {
    const Vec2 view_px = DifferenceCentroid(view_a, view_b, c.expected_px, 14);
    EXPECT_LT((view_px - c.expected_px).norm(), 0.5) << c.expected_px.transpose() << " got " << view_px.transpose();
    const Vec2 frame_px = DifferenceCentroid(frame_a, frame_b, c.expected_px, 14);
    EXPECT_LT((frame_px - c.expected_px).norm(), 1.0) << c.expected_px.transpose() << " got " << frame_px.transpose();
    worst_view = std::max(worst_view, (view_px - c.expected_px).norm());
    worst_frame = std::max(worst_frame, (frame_px - c.expected_px).norm());
  }
  std::printf("marker reprojection error: worst %.3f px (instantaneous view), %.3f px (blurred frame, %d renders)\n",
              worst_view, worst_frame, subexposures);
}

TEST(SynthRender, DeterministicForASeed) {
  SynthOptions o = SmallOptions();
  o.illumination = "outdoor";
  const cv::Mat a = SynthRenderer(o).RenderFrame(7);
  const cv::Mat b = SynthRenderer(o).RenderFrame(7);
  ASSERT_EQ(a.size(), cv::Size(640, 360));
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  o.seed = 6;
  const cv::Mat c = SynthRenderer(o).RenderFrame(7);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1) / a.total(), 10.0);
}

// Mip-mapping: with a low camera pitch (ground out to a few hundred metres)
// a view matches a 4x4 supersampled render box-filtered down: small
// difference, and no more high-frequency (Laplacian) energy than the
// reference, which aliasing would add (plain bilinear sampling gives a mean
// difference of 3.4 and 1.33x the energy here), nor much less (over-blur).
TEST(SynthRender, FarGroundDoesNotAlias) {
  SynthOptions o = SmallOptions();
  o.building_density = o.tree_density = o.pole_density = 0;
  o.camera_pitch_deg = 15.0;
  SynthOptions big = o;
  big.width *= 4, big.height *= 4;
  const SynthRenderer small_renderer(o), big_renderer(big);
  const double t = 0.4;
  const SE3 T_w_c = small_renderer.Trajectory().TruePose(t);
  const cv::Mat view = small_renderer.RenderView(T_w_c, t);
  cv::Mat reference;
  cv::resize(big_renderer.RenderView(T_w_c, t), reference, view.size(), 0, 0, cv::INTER_AREA);
  // Upper half: far ground (and a little sky), where a pixel covers many texels.
  const cv::Rect far(0, 0, view.cols, view.rows / 2);
  const double mean_abs = cv::norm(view(far), reference(far), cv::NORM_L1) / (far.area() * 3.0);
  cv::Mat lap_view, lap_reference;
  cv::Laplacian(view(far), lap_view, CV_32F);
  cv::Laplacian(reference(far), lap_reference, CV_32F);
  const double energy_ratio = cv::norm(lap_view) / cv::norm(lap_reference);
  std::printf("far ground vs 4x4 supersampled reference: mean |difference| %.2f grey levels, Laplacian energy %.2fx\n",
              mean_abs, energy_ratio);
  EXPECT_LT(mean_abs, 2.5);
  EXPECT_LT(energy_ratio, 1.05);
  EXPECT_GT(energy_ratio, 0.6);
  // The texture has real contrast there (the test is not trivially met).
  cv::Scalar mean, stddev;
  cv::meanStdDev(reference(far), mean, stddev);
  EXPECT_GT(stddev[1], 12.0);
}

// --texture images are used (ground fields, facades); a file that is not an
// image is rejected with the options' message.
TEST(SynthRender, UsesTextureImages) {
  const std::string dir = std::string(FWSLAM_TEST_DATA_DIR);
  cv::Mat photo(64, 96, CV_8UC3);
  cv::randu(photo, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::imwrite(dir + "/synth_texture.png", photo);
  SynthOptions o = SmallOptions();
  const cv::Mat plain = SynthRenderer(o).RenderFrame(3);
  o.textures = {dir + "/synth_texture.png"};
  const cv::Mat textured = SynthRenderer(o).RenderFrame(3);
  EXPECT_GT(cv::norm(plain, textured, cv::NORM_L1) / plain.total(), 1.0);
  {
    std::FILE* f = std::fopen((dir + "/synth_not_an_image.png").c_str(), "w");
    std::fputs("not a png", f);
    std::fclose(f);
  }
  o.textures = {dir + "/synth_not_an_image.png"};
  try {
    SynthRenderer renderer(o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "fw_synth options: cannot read texture '" + dir + "/synth_not_an_image.png'");
  }
}

TEST(SynthRender, DarkAlternatingIlluminationDimsFrames) {
  SynthOptions o = SmallOptions();
  o.seconds = 6.0;
  o.illumination = "dark-alternating";
  const SynthRenderer renderer(o);
  int dark = -1, bright = -1;
  for (int i = 0; i < renderer.NumFrames(); ++i) {
    const double g = renderer.ExposureGain(renderer.FrameTime(i));
    if (g < 0.33 && dark < 0) dark = i;
    if (g > 0.97 && bright < 0) bright = i;
  }
  ASSERT_GE(dark, 0);
  ASSERT_GE(bright, 0);
  const double ratio = cv::mean(renderer.RenderFrame(dark))[1] / cv::mean(renderer.RenderFrame(bright))[1];
  EXPECT_NEAR(ratio, renderer.ExposureGain(renderer.FrameTime(dark)) / renderer.ExposureGain(renderer.FrameTime(bright)),
              0.1);
}

// --blackout: the frames of the stretch carry nothing but read noise (a
// covered lens), the others the scene as usual.
TEST(SynthRender, BlackoutFramesAreBlack) {
  SynthOptions o = SmallOptions();
  o.blackout_start_s = 0.5;
  o.blackout_duration_s = 1.0;
  const SynthRenderer renderer(o);
  const int before = static_cast<int>(0.4 * o.fps), inside = static_cast<int>(1.0 * o.fps),
            after = static_cast<int>(1.6 * o.fps);
  ASSERT_FALSE(o.InBlackout(renderer.FrameTime(before)));
  ASSERT_TRUE(o.InBlackout(renderer.FrameTime(inside)));
  ASSERT_FALSE(o.InBlackout(renderer.FrameTime(after)));
  cv::Scalar mean, deviation;
  cv::meanStdDev(renderer.RenderFrame(inside), mean, deviation);
  EXPECT_LT(mean[1], 1.0);  // Grey levels: half the read noise clips at 0.
  EXPECT_LT(deviation[1], 2.0 * o.noise_read_dn);
  EXPECT_GT(cv::mean(renderer.RenderFrame(before))[1], 40.0);
  EXPECT_GT(cv::mean(renderer.RenderFrame(after))[1], 40.0);
}

}  // namespace
}  // namespace fwslam
