// One palette for every picture (sodnf-plot, sodnf-view): colour i is the
// i-th label in order of first appearance in a session (both tools read a
// session's presentations in the same order, so a label has one colour in
// both), or place id i. 20 colours (the Tableau 20), BGR; grey for none.
#ifndef SODNF_TOOLS_PALETTE_H
#define SODNF_TOOLS_PALETTE_H
#include <opencv2/core.hpp>

inline cv::Scalar sodnf_colour(int i)
{
    static const cv::Scalar p[20] = {
        {180, 119, 31},  {14, 127, 255},  {44, 160, 44},   {40, 39, 214},   {189, 103, 148},
        {75, 86, 140},   {194, 119, 227}, {127, 127, 127}, {34, 189, 188},  {207, 190, 23},
        {232, 199, 174}, {120, 187, 255}, {138, 223, 152}, {150, 152, 255}, {213, 176, 197},
        {148, 156, 196}, {210, 182, 247}, {199, 199, 199}, {141, 219, 219}, {229, 218, 158}};
    return i < 0 ? cv::Scalar(170, 170, 170) : p[i % 20];
}

#endif
