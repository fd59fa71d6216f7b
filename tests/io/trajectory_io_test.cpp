#include "engine/io/trajectory_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/rng.h"
#include "engine/core/time.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

Timestamp Stamp(const char* text) { return ParseSeconds(text).value(); }

Trajectory RandomTrajectory(std::uint64_t seed, std::size_t n) {
  Rng rng(seed);
  Trajectory t;
  const char* stamps[] = {"1305031098.6659", "1305031102.160407", "1305031102.194330001", "1305031102.5"};
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(rng.Gaussian(0, 1), rng.Gaussian(0, 1), rng.Gaussian(0, 1), rng.Gaussian(0, 1)).normalized();
    const Eigen::Vector3d p(rng.Uniform(-100, 100), rng.Uniform(-1e-3, 1e-3), rng.Uniform(-1e6, 1e6));
    const Timestamp stamp = i < 4 ? Stamp(stamps[i]) : Stamp("1305031103") + rng.UniformInt(0, 999'999'999'999);
    t.Add(stamp, Pose3(q, p));
  }
  return t;
}

void ExpectSameTrajectory(const Trajectory& a, const Trajectory& b, double rotation_tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].stamp, b[i].stamp) << i;
    EXPECT_EQ(a[i].pose.translation(), b[i].pose.translation()) << i;
    EXPECT_LT(a[i].pose.rotation().angularDistance(b[i].pose.rotation()), rotation_tolerance) << i;
  }
}

std::string Contents(const std::string& path) { return ReadFileToString(path).value(); }

// "path:line: ..." for the first error of a text.
std::string ReadTumError(const testing::TempDir& dir, const std::string& text) {
  const std::string path = dir.File("bad.txt");
  testing::WriteText(path, text);
  const auto r = ReadTumTrajectory(path);
  EXPECT_FALSE(r.ok()) << text;
  return r.ok() ? "" : r.status().message();
}

TEST(TumTrajectoryTest, WriteThenReadIsLossless) {
  testing::TempDir dir;
  const Trajectory t = RandomTrajectory(1, 200);
  ASSERT_TRUE(WriteTumTrajectory(dir.File("traj.txt"), t).ok());
  const auto back = ReadTumTrajectory(dir.File("traj.txt"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameTrajectory(t, *back, 1e-15);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector4d d = t[i].pose.rotation().coeffs() - (*back)[i].pose.rotation().coeffs();
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-15) << i;  // the sign is kept too
  }
  EXPECT_EQ(back->name, "traj");
  // Stamps are written exactly, without needless zeros; no temporary is left.
  const std::string text = Contents(dir.File("traj.txt"));
  EXPECT_EQ(text.rfind("# timestamp tx ty tz qx qy qz qw\n", 0), 0u);
  EXPECT_NE(text.find("\n1305031098.6659 "), std::string::npos);
  EXPECT_NE(text.find("\n1305031102.194330001 "), std::string::npos);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
}

TEST(TumTrajectoryTest, ReadsCommentsBlankLinesCommasAndTabsAndSorts) {
  testing::TempDir dir;
  const std::string path = dir.File("rgbdslam.txt");
  testing::WriteText(path,
                     "# ground truth trajectory\n"
                     "\n"
                     "1305031098.6759 1 2 3 0 0 0 2\n"  // non-unit quaternion
                     "   # indented comment\r\n"
                     "1305031098.6659,4,5,6,0,0,0,1\n"
                     "1305031098.6859\t7\t8\t9\t0 0 1 1\r\n"
                     "  \t \n");
  const auto t = ReadTumTrajectory(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 3u);
  EXPECT_EQ((*t)[0].stamp, 1305031098665900000);
  EXPECT_EQ((*t)[0].pose.translation(), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ((*t)[1].stamp, 1305031098675900000);
  EXPECT_EQ((*t)[1].pose.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ((*t)[2].stamp, 1305031098685900000);
  EXPECT_EQ((*t)[2].pose.translation(), Eigen::Vector3d(7, 8, 9));
  EXPECT_NEAR((*t)[1].pose.rotation().w(), 1.0, 1e-15);
  EXPECT_NEAR((*t)[2].pose.rotation().z(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR((*t)[2].pose.rotation().norm(), 1.0, 1e-15);
  EXPECT_EQ(t->name, "rgbdslam");
}

TEST(TumTrajectoryTest, TinyAndHugeQuaternionsAreNormalizedWithoutOverflow) {
  testing::TempDir dir;
  testing::WriteText(dir.File("q.txt"), "1 0 0 0 1e-300 0 0 1e-300\n2 0 0 0 1e300 1e300 0 0\n");
  const auto t = ReadTumTrajectory(dir.File("q.txt"));
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_NEAR((*t)[0].pose.rotation().x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR((*t)[1].pose.rotation().y(), std::sqrt(0.5), 1e-15);
}

TEST(TumTrajectoryTest, MalformedLinesAreErrorsNamingFileLineAndWhatWasExpected) {
  testing::TempDir dir;
  const std::string p = dir.File("bad.txt");
  const std::string ok = "1.0 0 0 0 0 0 0 1\n";
  std::string m = ReadTumError(dir, "# c\n" + ok + "2.0 0 0 0 0 0 1\n");
  EXPECT_EQ(m, p + ":3: expected 8 values 'timestamp tx ty tz qx qy qz qw', got 7");
  m = ReadTumError(dir, ok + "2.0s 0 0 0 0 0 0 1\n");
  EXPECT_EQ(m, p + ":2: expected a timestamp in seconds, got '2.0s'");
  m = ReadTumError(dir, ok + ok + "3 0 nan 0 0 0 0 1\n");
  EXPECT_EQ(m, p + ":3: expected a finite number for ty, got 'nan'");
  m = ReadTumError(dir, "1 0 0 0 0 0 0 1e999\n");
  EXPECT_EQ(m, p + ":1: expected a finite number for qw, got '1e999'");
  m = ReadTumError(dir, ok + "2 0 0 0 0 0 0 0\n");
  EXPECT_EQ(m, p + ":2: expected a rotation quaternion 'qx qy qz qw', got the zero quaternion");
  m = ReadTumError(dir, "# only a comment\n\n");
  EXPECT_EQ(m, p + ": expected poses 'timestamp tx ty tz qx qy qz qw', found none");
  m = ReadTumError(dir, std::string("1 0 0 0 0 0 0 1 \x01\xff\n"));
  EXPECT_EQ(m, p + ":1: expected 8 values 'timestamp tx ty tz qx qy qz qw', got 9");
  EXPECT_EQ(ReadTumTrajectory(dir.File("missing.txt")).status().code(), StatusCode::kNotFound);
}

TEST(TumTrajectoryTest, FuzzedFilesGiveATrajectoryOrAnErrorNamingTheFile) {
  const std::string valid =
      "# timestamp tx ty tz qx qy qz qw\n"
      "1305031102.160407 1.344379 0.627206 1.661754 0.658249 0.611043 -0.294444 -0.326553\n"
      "1305031102.194330 1.343641 0.626458 1.652408 0.657327 0.613265 -0.295150 -0.323593\n"
      "1305031102.226738 1.338382 0.625665 1.641460 0.657713 0.615255 -0.294626 -0.319485\n"
      "1305031102.262886 1.325627 0.624485 1.632561 0.659141 0.617445 -0.292536 -0.314195\n";
  testing::TempDir dir;
  const std::string path = dir.File("fuzz.txt");
  int errors = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const auto& variant : testing::Mutate(valid, seed)) {
      testing::WriteText(path, variant.text);
      const auto t = ReadTumTrajectory(path);
      if (t.ok()) {
        EXPECT_FALSE(t->empty()) << variant.name;
        for (std::size_t i = 0; i < t->size(); ++i) {
          EXPECT_NEAR((*t)[i].pose.rotation().norm(), 1.0, 1e-12) << variant.name;
          EXPECT_TRUE((*t)[i].pose.translation().allFinite()) << variant.name;
          if (i > 0) {
            EXPECT_LE((*t)[i - 1].stamp, (*t)[i].stamp) << variant.name;
          }
        }
      } else {
        ++errors;
        EXPECT_EQ(t.status().message().rfind(path + ":", 0), 0u) << variant.name << ": " << t.status().message();
      }
    }
  }
  EXPECT_GT(errors, 10);
}

TEST(KittiPosesTest, WriteThenReadRoundTripsWithAndWithoutATimesFile) {
  testing::TempDir dir;
  const Trajectory t = RandomTrajectory(2, 100);
  ASSERT_TRUE(WriteKittiPoses(dir.File("00.txt"), t, dir.File("times.txt")).ok());
  const auto back = ReadKittiPoses(dir.File("00.txt"), dir.File("times.txt"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameTrajectory(t, *back, 1e-12);
  EXPECT_EQ(back->name, "00");
  // Without stamps: 10 Hz from 0.
  const auto indexed = ReadKittiPoses(dir.File("00.txt"));
  ASSERT_TRUE(indexed.ok());
  ASSERT_EQ(indexed->size(), t.size());
  EXPECT_EQ((*indexed)[0].stamp, 0);
  EXPECT_EQ((*indexed)[37].stamp, 3'700'000'000);
  EXPECT_EQ((*indexed)[37].pose.translation(), t[37].pose.translation());
  ASSERT_TRUE(WriteKittiPoses(dir.File("again.txt"), *indexed).ok());
  ExpectSameTrajectory(*indexed, ReadKittiPoses(dir.File("again.txt")).value(), 1e-12);
}

TEST(KittiPosesTest, ReadsTheDevkitsPrintedNumbers) {
  testing::TempDir dir;
  testing::WriteText(dir.File("00.txt"),
                     "1.000000e+00 9.043680e-12 2.326809e-11 5.551115e-17 9.043683e-12 1.000000e+00 2.392370e-10 "
                     "3.330669e-16 2.326810e-11 2.392370e-10 9.999999e-01 -4.440892e-16\n"
                     "9.999978e-01 5.272628e-04 -2.066935e-03 -4.690294e-02 -5.296506e-04 9.999992e-01 "
                     "-1.154865e-03 -2.839928e-02 2.066324e-03 1.155958e-03 9.999971e-01 8.586941e-01\n");
  testing::WriteText(dir.File("times.txt"), "0.000000e+00\n1.036990e-01\n");
  const auto t = ReadKittiPoses(dir.File("00.txt"), dir.File("times.txt"));
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 2u);
  EXPECT_EQ((*t)[1].stamp, 103'699'000);
  EXPECT_NEAR((*t)[1].pose.translation().z(), 0.8586941, 1e-15);
  EXPECT_NEAR((*t)[0].pose.RotationAngle(), 0.0, 1e-6);
  EXPECT_NEAR((*t)[1].pose.rotation().norm(), 1.0, 1e-15);
  const Eigen::Matrix3d r = (*t)[1].pose.rotationMatrix();
  EXPECT_NEAR(r(0, 1), 5.272628e-04, 1e-6);
  EXPECT_NEAR(r(2, 0), 2.066324e-03, 1e-6);
}

TEST(KittiPosesTest, MalformedFilesAreErrorsNamingFileAndLine) {
  testing::TempDir dir;
  const std::string p = dir.File("p.txt");
  const std::string identity = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  testing::WriteText(p, identity + "1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_EQ(ReadKittiPoses(p).status().message(), p + ":2: expected 12 values (row-major 3x4 matrix [R|t]), got 11");
  testing::WriteText(p, "1 0 0 0 0 1 0 x 0 0 1 0\n");
  EXPECT_EQ(ReadKittiPoses(p).status().message(), p + ":1: expected a finite number for ty, got 'x'");
  for (const char* bad : {"2 0 0 0 0 2 0 0 0 0 2 0\n", "1 0 0 0 0 1 0 0 0 0 -1 0\n", "1e300 0 0 0 0 1 0 0 0 0 1 0\n"}) {
    testing::WriteText(p, identity + bad);
    EXPECT_EQ(ReadKittiPoses(p).status().message(),
              p + ":2: expected a rotation matrix in columns 1-3 (orthonormal, determinant +1)")
        << bad;
  }
  testing::WriteText(p, identity + identity);
  const std::string times = dir.File("times.txt");
  testing::WriteText(times, "0.0\n");
  EXPECT_EQ(ReadKittiPoses(p, times).status().message(),
            times + ": expected one stamp per pose of " + p + " (2), got 1");
  testing::WriteText(times, "0.0\n0.1 0.2\n");
  EXPECT_EQ(ReadKittiPoses(p, times).status().message(),
            times + ":2: expected one timestamp in seconds per line, got 2 values");
  testing::WriteText(times, "0.0\nsoon\n");
  EXPECT_EQ(ReadKittiPoses(p, times).status().message(), times + ":2: expected a timestamp in seconds, got 'soon'");
  EXPECT_EQ(ReadKittiPoses(p, dir.File("none.txt")).status().code(), StatusCode::kNotFound);
  testing::WriteText(p, "");
  EXPECT_EQ(ReadKittiPoses(p).status().message(), p + ": expected poses (12 values per line), found none");
}

TEST(KittiPosesTest, FuzzedFilesGiveATrajectoryOrAnErrorNamingTheFile) {
  const std::string poses =
      "1.000000e+00 9.043680e-12 2.326809e-11 5.551115e-17 9.043683e-12 1.000000e+00 2.392370e-10 "
      "3.330669e-16 2.326810e-11 2.392370e-10 9.999999e-01 -4.440892e-16\n"
      "9.999978e-01 5.272628e-04 -2.066935e-03 -4.690294e-02 -5.296506e-04 9.999992e-01 "
      "-1.154865e-03 -2.839928e-02 2.066324e-03 1.155958e-03 9.999971e-01 8.586941e-01\n"
      "9.999910e-01 1.048972e-03 -4.131348e-03 -9.374345e-02 -1.058514e-03 9.999968e-01 "
      "-2.308104e-03 -5.676064e-02 4.128913e-03 2.312456e-03 9.999887e-01 1.716275e+00\n";
  const std::string times = "0.000000e+00\n1.036990e-01\n2.072490e-01\n";
  testing::TempDir dir;
  const std::string p = dir.File("fuzz.txt");
  const std::string tp = dir.File("fuzz_times.txt");
  int variants = 0, errors = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const auto& variant : testing::Mutate(poses, seed)) {
      testing::WriteText(p, variant.text);
      const auto t = ReadKittiPoses(p);
      ++variants;
      if (!t.ok()) {
        ++errors;
        EXPECT_EQ(t.status().message().rfind(p + ":", 0), 0u) << variant.name << ": " << t.status().message();
        continue;
      }
      EXPECT_FALSE(t->empty()) << variant.name;
      for (const StampedPose& sp : *t) {
        EXPECT_NEAR(sp.pose.rotation().norm(), 1.0, 1e-12) << variant.name;
        EXPECT_TRUE(sp.pose.translation().allFinite()) << variant.name;
      }
    }
    testing::WriteText(p, poses);
    for (const auto& variant : testing::Mutate(times, seed)) {
      testing::WriteText(tp, variant.text);
      const auto t = ReadKittiPoses(p, tp);
      ++variants;
      if (!t.ok()) {
        ++errors;
        EXPECT_EQ(t.status().message().rfind(tp + ":", 0), 0u) << variant.name << ": " << t.status().message();
        continue;
      }
      EXPECT_EQ(t->size(), 3u) << variant.name;
      for (std::size_t i = 1; i < t->size(); ++i) EXPECT_LE((*t)[i - 1].stamp, (*t)[i].stamp) << variant.name;
    }
  }
  EXPECT_GT(errors, variants / 4);  // the mutations do reach the checks
  EXPECT_LT(errors, variants);      // and harmless ones are accepted
}

TEST(TumTrajectoryTest, ReadsEveryTumFileOfTheDataFolder) {
  LS_REQUIRE_DATA("tum/groundtruth");
  LS_REQUIRE_DATA("tum/estimates");
  int files = 0;
  for (const char* folder : {"tum/groundtruth", "tum/estimates"}) {
    for (const auto& entry : std::filesystem::directory_iterator(testing::DataPath(folder))) {
      const std::string path = entry.path().string();
      const auto t = ReadTumTrajectory(path);
      ASSERT_TRUE(t.ok()) << t.status().ToString();
      // One pose per non-comment line.
      const std::string text = Contents(path);
      std::size_t lines = 0;
      for (std::size_t b = 0; b < text.size();) {
        std::size_t e = text.find('\n', b);
        if (e == std::string::npos) e = text.size();
        if (e > b && text[b] != '#') ++lines;
        b = e + 1;
      }
      EXPECT_EQ(t->size(), lines) << path;
      EXPECT_GT(t->size(), 500u) << path;
      ++files;
    }
  }
  EXPECT_EQ(files, 22);
  // The first pose of fr1/xyz ground truth, exactly.
  const auto xyz = ReadTumTrajectory(testing::DataPath("tum/groundtruth/rgbd_dataset_freiburg1_xyz-groundtruth.txt"));
  ASSERT_TRUE(xyz.ok());
  EXPECT_EQ((*xyz)[0].stamp, 1305031098665900000);
  EXPECT_EQ((*xyz)[0].pose.translation(), Eigen::Vector3d(1.3563, 0.6305, 1.6380));
}

}  // namespace
}  // namespace locstudio
