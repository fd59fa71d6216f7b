#pragma once
// Pose3 from OpenCV's rotation vector and translation (cv::solvePnP's rvec,
// tvec: the transform mapping the object's points into the camera). Only
// for engine/vision's .cpp files: it includes OpenCV, which our public
// headers keep out.

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "engine/core/pose.h"

namespace locstudio {

inline Pose3 PoseFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = R.at<double>(r, c);
    m(r, 3) = tvec.at<double>(r);
  }
  return Pose3::FromMatrix(m);
}

}  // namespace locstudio
