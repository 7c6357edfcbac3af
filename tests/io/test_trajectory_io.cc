#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fwslam/core/error.h"
#include "fwslam/io/trajectory_io.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "fwslam_test_trajectory_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string ErrorOf(const std::string& path) {
  return test::ErrorMessage([&] { ReadTumTrajectory(path); });
}

TEST(TrajectoryIo, RoundTripKeepsFullPrecision) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.timestamp = 1.0 / 3.0 + i * 0.1;
    p.T_w_c = MakeSE3(Quat(Eigen::AngleAxisd(0.3 + i, Vec3(1, 2, 3).normalized())), Vec3(1.0 / 7, -2.0 / 9, i * 1e-7));
    poses.push_back(p);
  }
  const std::string path = TempPath("round_trip.txt");
  WriteTumTrajectory(path, poses, "test");
  const auto read = ReadTumTrajectory(path);
  ASSERT_EQ(read.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(read[i].timestamp, poses[i].timestamp);
    EXPECT_EQ((read[i].T_w_c.translation() - poses[i].T_w_c.translation()).norm(), 0.0);
    EXPECT_LT((read[i].T_w_c.linear() - poses[i].T_w_c.linear()).norm(), 1e-15);
  }
}

TEST(TrajectoryIo, ReadsCommentsAndNormalizesQuaternion) {
  const std::string path = TempPath("comments.txt");
  WriteText(path, "# header\n\n1.5 1 2 3 0 0 0 2\n  # indented comment\n2.5 4 5 6 0 0 1 1\n");
  const auto poses = ReadTumTrajectory(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].timestamp, 1.5);
  EXPECT_TRUE(poses[0].T_w_c.linear().isIdentity(1e-15));
  EXPECT_EQ(poses[1].T_w_c.translation(), Vec3(4, 5, 6));
  EXPECT_NEAR(Eigen::AngleAxisd(poses[1].T_w_c.linear()).angle(), M_PI / 2, 1e-12);
}

TEST(TrajectoryIo, MalformedInputNamesFileAndLine) {
  const std::string path = TempPath("bad.txt");
  WriteText(path, "# ok\n0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n");
  EXPECT_EQ(ErrorOf(path), path + ":3: expected 8 fields 't tx ty tz qx qy qz qw', got 7");
  WriteText(path, "0 0 0 0 0 0 0 1\n1 0 x 0 0 0 0 1\n");
  EXPECT_EQ(ErrorOf(path), path + ":2: field 3 'x' is not a finite number");
  WriteText(path, "0 0 0 0 0 0 0 nan\n");
  EXPECT_EQ(ErrorOf(path), path + ":1: field 8 'nan' is not a finite number");
  WriteText(path, "0 0 0 0 0 0 0 0\n");
  EXPECT_EQ(ErrorOf(path), path + ":1: quaternion has zero norm");
  EXPECT_EQ(ErrorOf(TempPath("missing.txt")), TempPath("missing.txt") + ": cannot open trajectory file");
  EXPECT_THROW(WriteTumTrajectory("/nonexistent_dir/x.txt", {}), Error);
}

TEST(TrajectoryIo, WritesTumLinesAndNamesAnUnwritableFile) {
  const std::string path = TempPath("tum_lines.txt");
  SE3 T = MakeSE3(Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ())), Vec3(1, -2, 3.5));
  WriteTumTrajectory(path, {{0.25, T}});
  std::ifstream in(path);
  double t, x, y, z, qx, qy, qz, qw;
  in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  EXPECT_EQ(t, 0.25);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(y, -2.0);
  EXPECT_EQ(z, 3.5);
  EXPECT_NEAR(qz, std::sin(0.25), 1e-15);
  EXPECT_NEAR(qw, std::cos(0.25), 1e-15);
  EXPECT_EQ(qx, 0.0);
  EXPECT_EQ(qy, 0.0);
  EXPECT_EQ(test::ErrorMessage([&] { WriteTumTrajectory("/nonexistent/dir/t.txt", {}); }),
            "/nonexistent/dir/t.txt: cannot open for writing (No such file or directory)");
}

// The line layout System's trajectories have always had (its own writer
// until it moved here): no comment line, the shortest %.17g text, one space.
TEST(TrajectoryIo, LineLayoutIsByteExact) {
  const std::string path = TempPath("layout.txt");
  WriteTumTrajectory(path, {{1.5, MakeSE3(Quat::Identity(), Vec3(0.1, -0.0, 2))}});
  std::ifstream in(path);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text, "1.5 0.10000000000000001 -0 2 0 0 0 1\n");
}

}  // namespace
}  // namespace fwslam
