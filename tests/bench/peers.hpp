/* peers.hpp - conversions between vvs types and OpenCV / ViSP types. */
#ifndef VVS_BENCH_PEERS_HPP
#define VVS_BENCH_PEERS_HPP

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "bench.hpp"

namespace bench {

inline cv::Mat cv_K(const vvs_camera &c)
{
    return (cv::Mat_<double>(3, 3) << c.p[VVS_P_PX], 0, c.p[VVS_P_U0], 0, c.p[VVS_P_PY], c.p[VVS_P_V0], 0, 0, 1);
}

inline void cv_from_pose(const vvs_pose &p, cv::Mat &rvec, cv::Mat &tvec)
{
    cv::Mat R(3, 3, CV_64F);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R.at<double>(i, j) = p.R.m[i][j];
    cv::Rodrigues(R, rvec);
    tvec = (cv::Mat_<double>(3, 1) << p.t.x, p.t.y, p.t.z);
}

inline bool pose_from_cv(const cv::Mat &rvec, const cv::Mat &tvec, vvs_pose &p)
{
    if (rvec.total() != 3 || tvec.total() != 3)
        return false;
    cv::Mat r, t, R;
    rvec.convertTo(r, CV_64F);
    tvec.convertTo(t, CV_64F);
    cv::Rodrigues(r, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            p.R.m[i][j] = R.at<double>(i, j);
    p.t.x = t.at<double>(0);
    p.t.y = t.at<double>(1);
    p.t.z = t.at<double>(2);
    return std::isfinite(p.t.x) && std::isfinite(p.t.y) && std::isfinite(p.t.z);
}

inline vpHomogeneousMatrix visp_from_pose(const vvs_pose &p)
{
    vpHomogeneousMatrix M;
    for (unsigned i = 0; i < 3; i++) {
        for (unsigned j = 0; j < 3; j++)
            M[i][j] = p.R.m[i][j];
    }
    M[0][3] = p.t.x;
    M[1][3] = p.t.y;
    M[2][3] = p.t.z;
    return M;
}

inline vvs_pose pose_from_visp(const vpHomogeneousMatrix &M)
{
    vvs_pose p;
    for (unsigned i = 0; i < 3; i++)
        for (unsigned j = 0; j < 3; j++)
            p.R.m[i][j] = M[i][j];
    p.t.x = M[0][3];
    p.t.y = M[1][3];
    p.t.z = M[2][3];
    return p;
}

inline bool pose_finite(const vvs_pose &p)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (!std::isfinite(p.R.m[i][j]))
                return false;
    return std::isfinite(p.t.x) && std::isfinite(p.t.y) && std::isfinite(p.t.z);
}

double median(std::vector<double> v);

} // namespace bench

#endif
