/* colormap.h: the fixed colour maps of eval's coloured PLY (MeshLab reads "quality"
 * and "red green blue" vertex properties).
 *
 *   cmap_sequential(t)  for values and for unsigned errors (angles): dark violet at
 *                       t = 0 through blue, teal and green to pale yellow at t = 1;
 *                       relative luminance increasing in t (strictly between any
 *                       two of 65 equally spaced t; finer steps can dip by the
 *                       rounding of one 8-bit channel, below 1e-3 in luminance).
 *   cmap_diverging(t)   for signed errors, used symmetrically (t = 1/2 is error 0):
 *                       blue at t = 0, neutral light grey at t = 1/2, red at t = 1;
 *                       luminance increasing on [0, 1/2] and decreasing on [1/2, 1].
 * Both are piecewise linear in sRGB between the control points listed in
 * colormap.c (our own choice, documented in docs/eval.md); t is clamped to [0, 1];
 * a NaN t gives the neutral grey 128 128 128 (a vertex without a value).
 * cmap_scale maps a value v to t over [lo, hi] (clamped); with diverging = 1 the
 * range is [-M, M] with M = max(|lo|, |hi|), so 0 maps to 1/2.
 * cmap_luminance: relative luminance (Rec. 709 weights of the linearised sRGB
 * components, IEC 61966-2-1 transfer function), for tests and docs.            */
#ifndef COLORMAP_H
#define COLORMAP_H

void cmap_sequential(double t, unsigned char rgb[3]);
void cmap_diverging(double t, unsigned char rgb[3]);
double cmap_scale(double v, double lo, double hi, int diverging);
double cmap_luminance(const unsigned char rgb[3]);

#endif
