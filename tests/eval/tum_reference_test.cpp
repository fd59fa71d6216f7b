// ATE and RPE against the figures of the TUM RGB-D benchmark's own scripts
// (evaluate_ate.py, evaluate_rpe.py --fixed_delta --delta 1 --delta_unit s)
// on RGBDSLAM's estimates, as listed in shared/data/tum/REFERENCE.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/eval/evaluation.h"
#include "engine/io/trajectory_io.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct Figures {
  double rmse, mean, median, std, min, max;
};

struct Reference {
  const char* sequence;
  std::size_t ate_pairs;
  Figures ate_m;
  std::size_t rpe_pairs;
  Figures rpe_m;
  Figures rpe_deg;  // median not given (the script prints it in radians)
};

// REFERENCE.md.
const Reference kReferences[] = {
    {"freiburg1_xyz",
     786,
     {0.013473, 0.012029, 0.011176, 0.006068, 0.000939, 0.034727},
     753,
     {0.021217, 0.019524, 0.019309, 0.008307, 0.000125, 0.048152},
     {0.934480, 0.841472, 0, 0.406421, 0.051003, 2.295985}},
    {"freiburg1_desk",
     574,
     {0.025831, 0.023132, 0.021388, 0.011497, 0.004203, 0.079256},
     542,
     {0.033252, 0.029044, 0.026205, 0.016190, 0.001993, 0.097510},
     {1.599193, 1.384962, 0, 0.799562, 0.098139, 6.486776}},
    {"freiburg2_desk",
     2201,
     {0.095053, 0.093693, 0.094668, 0.016024, 0.047138, 0.145819},
     1981,
     {0.016701, 0.014460, 0.013011, 0.008357, 0.000388, 0.092612},
     {0.660730, 0.572731, 0, 0.329459, 0.045897, 3.010511}},
};

// Printed with 6 decimals: 1e-5 m covers the rounding.
void ExpectAte(const ErrorStats& s, const Figures& f) {
  EXPECT_NEAR(s.rmse, f.rmse, 1e-5);
  EXPECT_NEAR(s.mean, f.mean, 1e-5);
  EXPECT_NEAR(s.median, f.median, 1e-5);
  EXPECT_NEAR(s.std, f.std, 1e-5);
  EXPECT_NEAR(s.min, f.min, 1e-5);
  EXPECT_NEAR(s.max, f.max, 1e-5);
}

// Within 0.5 % (plus the print rounding of the smallest figures).
void ExpectRelative(double value, double reference, const char* what) {
  EXPECT_NEAR(value, reference, 0.005 * reference + 1e-6) << what;
}

void ExpectRpe(const ErrorStats& s, const Figures& f, bool with_median) {
  ExpectRelative(s.rmse, f.rmse, "rmse");
  ExpectRelative(s.mean, f.mean, "mean");
  if (with_median) {
    ExpectRelative(s.median, f.median, "median");
  }
  ExpectRelative(s.std, f.std, "std");
  ExpectRelative(s.min, f.min, "min");
  ExpectRelative(s.max, f.max, "max");
}

struct Loaded {
  Trajectory gt, est;
};

Loaded Load(const Reference& ref) {
  const std::string seq = ref.sequence;
  auto gt = ReadTumTrajectory(testing::DataPath("tum/groundtruth/rgbd_dataset_" + seq + "-groundtruth.txt"));
  auto est = ReadTumTrajectory(testing::DataPath("tum/estimates/" + seq + "-rgbdslam.txt"));
  EXPECT_TRUE(gt.ok()) << gt.status().ToString();
  EXPECT_TRUE(est.ok()) << est.status().ToString();
  if (!gt.ok() || !est.ok()) return {};
  return {std::move(gt).value(), std::move(est).value()};
}

void Print(const char* sequence, const char* label, const ErrorStats& s) {
  std::printf("%s %s: %zu pairs, rmse %.6f mean %.6f median %.6f std %.6f min %.6f max %.6f\n", sequence, label,
              s.count, s.rmse, s.mean, s.median, s.std, s.min, s.max);
}

class TumReferenceTest : public ::testing::TestWithParam<Reference> {};

TEST_P(TumReferenceTest, AteAndRpeMatchTheBenchmarkScripts) {
  LS_REQUIRE_DATA("tum/REFERENCE.md");
  const Reference& ref = GetParam();
  const Loaded data = Load(ref);
  ASSERT_FALSE(data.gt.empty());
  const EvaluationConfig config;  // the defaults are the scripts' defaults
  const auto result = Evaluate(data.gt, data.est, config);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->ate.pairs, ref.ate_pairs);
  ExpectAte(result->ate.translation_m, ref.ate_m);
  EXPECT_EQ(result->rpe.pairs, ref.rpe_pairs);
  {
    SCOPED_TRACE("RPE translation");
    ExpectRpe(result->rpe.translation_m, ref.rpe_m, true);
  }
  {
    SCOPED_TRACE("RPE rotation");
    ExpectRpe(result->rpe.rotation_deg, ref.rpe_deg, false);
  }
  Print(ref.sequence, "ATE [m]", result->ate.translation_m);
  Print(ref.sequence, "RPE trans [m]", result->rpe.translation_m);
  Print(ref.sequence, "RPE rot [deg]", result->rpe.rotation_deg);
}

// Stricter than the figures need: every figure rounds to the printed one,
// which holds only when exactly the script's pairs are chosen (a tie in the
// association broken the other way moves fr1/desk's ATE by ~8e-6 m).
TEST_P(TumReferenceTest, EveryFigureRoundsToTheScriptsPrintedDigits) {
  LS_REQUIRE_DATA("tum/REFERENCE.md");
  const Reference& ref = GetParam();
  const Loaded data = Load(ref);
  ASSERT_FALSE(data.gt.empty());
  const auto ate = ComputeAte(data.gt, data.est, EvaluationConfig());
  const auto rpe = ComputeRpe(data.gt, data.est, EvaluationConfig());
  ASSERT_TRUE(ate.ok() && rpe.ok());
  constexpr double kHalfDigit = 5e-7 + 1e-12;
  const auto expect_printed = [&](const ErrorStats& s, const Figures& f, bool with_median, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_NEAR(s.rmse, f.rmse, kHalfDigit);
    EXPECT_NEAR(s.mean, f.mean, kHalfDigit);
    if (with_median) {
      EXPECT_NEAR(s.median, f.median, kHalfDigit);
    }
    EXPECT_NEAR(s.std, f.std, kHalfDigit);
    EXPECT_NEAR(s.min, f.min, kHalfDigit);
    EXPECT_NEAR(s.max, f.max, kHalfDigit);
  };
  expect_printed(ate->translation_m, ref.ate_m, true, "ATE");
  expect_printed(rpe->translation_m, ref.rpe_m, true, "RPE translation");
  expect_printed(rpe->rotation_deg, ref.rpe_deg, false, "RPE rotation");
}

INSTANTIATE_TEST_SUITE_P(RgbdSlam, TumReferenceTest, ::testing::ValuesIn(kReferences),
                         [](const ::testing::TestParamInfo<Reference>& param_info) {
                           return std::string(param_info.param.sequence);
                         });

}  // namespace
}  // namespace locstudio
