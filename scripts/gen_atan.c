/* gen_atan.c: computes the polynomial of harness/fastmath.h's arctangent.
 *
 *   atan(u) = u + u^3 Q(u^2),   Q(w) = (atan(sqrt w) - sqrt w) / w^(3/2)
 *                                    = sum_{k>=1} (-1)^k w^(k-1) / (2k + 1),
 * for |u| <= U (w in [0, U^2]).  Q is smooth on [0, U^2] (its only singularity is at
 * w = -1, where atan has its branch points u = +-i), so its Chebyshev series on that
 * interval converges geometrically (ratio about 1 / (1 + 2/W + 2 sqrt((1 + 1/W)/W)),
 * W = U^2: 1/15 for W = 0.31).  The program evaluates Q by the power series above in
 * long double (60 terms, summed smallest first), takes its Chebyshev series on
 * [0, W] truncated after degree n (the coefficients c_k = (2/N) sum_j Q(w_j)
 * cos(pi k (j + 1/2) / N) at the N = 96 Chebyshev points w_j, in long double:
 * GSL's gsl_cheb_init does the same sum in double, whose rounding, about 1e-16 per
 * coefficient, was as large as the truncation error itself; the truncated series is
 * within a small factor of the minimax polynomial), converts it to monomial
 * coefficients in w in long double (the recurrence T_{k+1} = 2 s T_k - T_{k-1},
 * s = 2 w / W - 1), and rounds them to double.  It then measures the approximation on 200001 points of [0, U]: the
 * largest |u^3 (Q(u^2) - Q_n(u^2))| / atan(u), the relative error of the
 * arctangent caused by the truncation alone (rounding aside), which must stay far
 * below the double's 2^-53 = 1.1e-16.  It prints the coefficients c_0 .. c_n (Q_n(w)
 * = sum c_k w^k) as a C initialiser, with %.17g (each one reads back as the same
 * double), and the measured error.
 *
 *   scripts/gen_atan [U [n]]        defaults U = 0.56 (fastmath.h's range with its
 *                                   margin: direct ratios up to 0.55), n = 13
 *   make atan-coefs                 builds it and prints the table (scripts/atan.mk)
 * The table in harness/fastmath.h is this program's output for the defaults.    */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Q(w) by its power series, smallest terms first (w in [0, 0.5]: 60 terms are
 * below 2^-64 relative). */
static long double q_series(long double w)
{
    long double s = 0.0L;
    for (int k = 60; k >= 1; k--) {
        long double t = powl(w, (long double) (k - 1)) / (long double) (2 * k + 1);
        s += (k % 2 ? -t : t);
    }
    return s;
}

enum { NPTS = 96 };

/* Chebyshev coefficients c_0 .. c_n of Q on [0, W] (f = c_0 / 2 + sum c_k T_k). */
static void cheb_coeffs(long double W, int n, long double *c)
{
    const long double pi = 3.141592653589793238462643383279502884L;
    long double f[NPTS];
    for (int j = 0; j < NPTS; j++) {
        long double x = cosl(pi * (j + 0.5L) / NPTS); /* in [-1, 1] */
        f[j] = q_series(0.5L * W * (x + 1.0L));
    }
    for (int k = 0; k <= n; k++) {
        long double s = 0.0L;
        for (int j = 0; j < NPTS; j++)
            s += f[j] * cosl(pi * k * (j + 0.5L) / NPTS);
        c[k] = 2.0L * s / NPTS;
    }
}

int main(int argc, char **argv)
{
    double U = argc > 1 ? strtod(argv[1], NULL) : 0.56;
    int n = argc > 2 ? atoi(argv[2]) : 13;
    if (!(U > 0.0 && U <= 0.7) || n < 1 || n > 30) {
        fprintf(stderr, "gen_atan: U must be in (0, 0.7] and n in 1..30 (got %g, %d)\n", U, n);
        return 2;
    }
    double W = U * U;
    long double c[32];
    cheb_coeffs((long double) W, n, c);
    /* f(w) = c_0 / 2 + sum_{k=1..n} c_k T_k(s), s = (2 w - W) / W = a w + b. */
    long double a = 2.0L / W, b = -1.0L;
    long double Tm[32] = {0}, T[32] = {0}, Tn[32], mono[32] = {0};
    Tm[0] = 1.0L;       /* T_0 */
    T[0] = b, T[1] = a; /* T_1 = a w + b */
    mono[0] += 0.5L * c[0];
    for (int j = 0; j <= 1; j++)
        mono[j] += c[1] * T[j];
    for (int k = 2; k <= n; k++) {
        /* T_k = 2 (a w + b) T_{k-1} - T_{k-2} */
        for (int j = 0; j <= k; j++) {
            long double v = 2.0L * b * T[j] - Tm[j];
            if (j > 0)
                v += 2.0L * a * T[j - 1];
            Tn[j] = v;
        }
        for (int j = 0; j <= k; j++) {
            Tm[j] = T[j];
            T[j] = Tn[j];
            mono[j] += c[k] * T[j];
        }
    }
    double coef[32];
    for (int j = 0; j <= n; j++)
        coef[j] = (double) mono[j];
    /* The truncation error of atan with the rounded coefficients (Horner in long
     * double, so the rounding of the evaluation is left out). */
    double worst = 0.0, at = 0.0;
    for (int i = 1; i <= 200000; i++) {
        long double u = (long double) U * i / 200000.0L, w = u * u, q = 0.0L;
        for (int j = n; j >= 0; j--)
            q = q * w + (long double) coef[j];
        long double e = fabsl(u * w * (q_series(w) - q)) / atanl(u);
        if ((double) e > worst)
            worst = (double) e, at = (double) u;
    }
    printf("/* scripts/gen_atan %.17g %d: Q_n(w) = sum_k c_k w^k on w in [0, %.17g] */\n", U, n, W);
    printf("static const double HX_ATAN_C[%d] = {\n", n + 1);
    for (int j = 0; j <= n; j++)
        printf("    %.17g,\n", coef[j]);
    printf("};\n");
    printf("/* largest truncation error |u^3 (Q - Q_n)| / atan u on [0, U]: %.3g = 2^%.1f (at u = %.4f) */\n",
           worst, log2(worst), at);
    return 0;
}
