#ifndef SODNF_KMEANS_CV_H
#define SODNF_KMEANS_CV_H
/* The k-means baseline: OpenCV's cv::kmeans (k-means++ seeding, `attempts`
 * restarts, the most compact kept), seeded for reproducibility. C linkage:
 * the C tools link it, only they pull in OpenCV. */
#ifdef __cplusplus
extern "C" {
#endif

/* x: n rows of d floats. labels: n cluster indices in 0..k-1. 0 or -1. */
int baseline_kmeans(const float *x, int n, int d, int k, int attempts, unsigned long seed,
                    int *labels);

#ifdef __cplusplus
}
#endif
#endif
