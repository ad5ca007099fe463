#include "kmeans_cv.h"

#include <opencv2/core.hpp>

extern "C" int baseline_kmeans(const float *x, int n, int d, int k, int attempts,
                               unsigned long seed, int *labels)
{
    if (n < 1 || d < 1 || k < 1 || k > n)
        return -1;
    try {
        cv::Mat data(n, d, CV_32F, const_cast<float *>(x));
        cv::Mat lab, centres;
        cv::setRNGSeed(static_cast<int>(seed));
        cv::kmeans(data, k, lab, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 300, 1e-6),
                   attempts, cv::KMEANS_PP_CENTERS, centres);
        for (int i = 0; i < n; i++)
            labels[i] = lab.at<int>(i);
    } catch (const cv::Exception &) {
        return -1;
    }
    return 0;
}
