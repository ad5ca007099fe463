// One palette for every picture (sodnf-plot, sodnf-view): colour i is the
// i-th label in order of first appearance in a session (both tools read a
// session's presentations in the same order, so a label has one colour in
// both), or place id i. 20 colours (the Tableau 20), BGR; grey for none.
// Past 20 the marks change shape (sodnf_mark): colour i % 20, shape
// i / 20 (a disc, a square, a triangle, a cross): 80 before a mark repeats.
#ifndef SODNF_TOOLS_PALETTE_H
#define SODNF_TOOLS_PALETTE_H
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

inline cv::Scalar sodnf_colour(int i)
{
    static const cv::Scalar p[20] = {
        {180, 119, 31},  {14, 127, 255},  {44, 160, 44},   {40, 39, 214},   {189, 103, 148},
        {75, 86, 140},   {194, 119, 227}, {127, 127, 127}, {34, 189, 188},  {207, 190, 23},
        {232, 199, 174}, {120, 187, 255}, {138, 223, 152}, {150, 152, 255}, {213, 176, 197},
        {148, 156, 196}, {210, 182, 247}, {199, 199, 199}, {141, 219, 219}, {229, 218, 158}};
    return i < 0 ? cv::Scalar(170, 170, 170) : p[i % 20];
}

// Mark i at c, r pixels across its half: the picture's and its legend's.
inline void sodnf_mark(cv::Mat &img, cv::Point c, int i, int r)
{
    cv::Scalar col = sodnf_colour(i);
    switch (i < 0 ? 0 : (i / 20) % 4) {
    case 0: cv::circle(img, c, r, col, cv::FILLED, cv::LINE_AA); break;
    case 1: cv::rectangle(img, cv::Point(c.x - r, c.y - r), cv::Point(c.x + r, c.y + r), col, cv::FILLED); break;
    case 2: {
        cv::Point t[3] = {{c.x, c.y - r - 1}, {c.x - r - 1, c.y + r}, {c.x + r + 1, c.y + r}};
        cv::fillConvexPoly(img, t, 3, col, cv::LINE_AA);
        break;
    }
    default:
        cv::line(img, {c.x - r - 1, c.y - r - 1}, {c.x + r + 1, c.y + r + 1}, col, 2, cv::LINE_AA);
        cv::line(img, {c.x - r - 1, c.y + r + 1}, {c.x + r + 1, c.y - r - 1}, col, 2, cv::LINE_AA);
    }
}

#endif
