/* colormap.c: eval's fixed colour maps (see colormap.h, docs/eval.md).
 *
 * Each map is piecewise linear in sRGB between five control points at t = 0,
 * 1/4, 1/2, 3/4, 1 (components 0..255, rounded to the nearest integer).  The
 * points are our own, chosen so that lightness orders the values: the sequential
 * map's relative luminance rises strictly from t = 0 to t = 1, the diverging map's
 * rises to a neutral grey at t = 1/2 and falls again, with blue for negative and
 * red for positive errors.  Relative luminance Y = 0.2126 R + 0.7152 G + 0.0722 B
 * of the linearised components c = ((s + 0.055) / 1.055)^2.4 (s > 0.04045), else
 * s / 12.92 (sRGB, IEC 61966-2-1; Rec. 709 primaries).                          */
#include "colormap.h"

#include <math.h>

static const unsigned char seq_pts[5][3] = {
    {48, 18, 80}, {60, 80, 160}, {30, 145, 140}, {120, 195, 80}, {250, 235, 120}};
static const unsigned char div_pts[5][3] = {
    {40, 70, 170}, {135, 170, 225}, {235, 235, 235}, {235, 150, 125}, {175, 30, 40}};

static void interp(const unsigned char pts[5][3], double t, unsigned char rgb[3])
{
    if (isnan(t)) {
        rgb[0] = rgb[1] = rgb[2] = 128;
        return;
    }
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    double s = 4.0 * t;
    int k = (int) s;
    if (k > 3)
        k = 3;
    double w = s - k;
    for (int c = 0; c < 3; c++)
        rgb[c] = (unsigned char) lrint((1.0 - w) * pts[k][c] + w * pts[k + 1][c]);
}

void cmap_sequential(double t, unsigned char rgb[3]) { interp(seq_pts, t, rgb); }
void cmap_diverging(double t, unsigned char rgb[3]) { interp(div_pts, t, rgb); }

double cmap_scale(double v, double lo, double hi, int diverging)
{
    if (!isfinite(v))
        return (double) NAN;
    if (diverging) {
        double m = fmax(fabs(lo), fabs(hi));
        lo = -m;
        hi = m;
    }
    if (!(hi > lo))
        return 0.5;
    double t = (v - lo) / (hi - lo);
    return t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
}

static double lin(unsigned char s8)
{
    double s = s8 / 255.0;
    return s <= 0.04045 ? s / 12.92 : pow((s + 0.055) / 1.055, 2.4);
}

double cmap_luminance(const unsigned char rgb[3])
{
    return 0.2126 * lin(rgb[0]) + 0.7152 * lin(rgb[1]) + 0.0722 * lin(rgb[2]);
}
