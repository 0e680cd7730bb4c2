/* The kernels of a sweep step, compiled where compiled evaluation is on (capstan_ocp.kernels).

   grading_rate          the bisection of capstan_ocp.collocation.graded_widths, step for step,
   graded_widths         and the widths it grades, as numpy computes them;
   self_contact_margin   capstan_ocp.margins.self_contact_margin, the same culling and distances;
   route_path            the columns of a route solution's path, phase by phase, as
                         capstan_ocp.route_paths._phase_parts computes them;
   interp_gather         the sums of capstan_ocp.layout.interp_columns' collocation polynomials.

   Each is its Python function's operations in the same order (the library is compiled with
   -ffp-contract=off, so no product is fused into a sum), so each returns the same double
   (tests/test_kernels.py checks it). route_path's cos and sin are the C library's, which numpy's
   are for float64 where it has no vector version of its own (x86-64 without AVX-512, as here);
   the test says where they differ. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* The beta of g(beta) = expm1(beta / n_ref) / expm1(beta) = first: 64 halvings of (1e-9, 700). */
double grading_rate(double first, int n_ref) {
    double lo = 1e-9, hi = 700.0;
    for (int k = 0; k < 64; k++) {
        double mid = 0.5 * (lo + hi);
        if (expm1(mid / n_ref) / expm1(mid) > first)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* numpy's sum of a contiguous float64 array: its pairwise summation, eight accumulators over
   blocks of up to 128. */
static double pairwise(const double *a, int n) {
    if (n < 8) {
        double res = 0.;
        for (int i = 0; i < n; i++) res += a[i];
        return res;
    }
    if (n <= 128) {
        double r[8];
        for (int j = 0; j < 8; j++) r[j] = a[j];
        int i;
        for (i = 8; i < n - (n % 8); i += 8)
            for (int j = 0; j < 8; j++) r[j] += a[i + j];
        double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) res += a[i];
        return res;
    }
    int n2 = n / 2;
    n2 -= n2 % 8;
    return pairwise(a, n2) + pairwise(a + n2, n - n2);
}

double numpy_sum(const double *a, int n) { return pairwise(a, n); }

/* graded_widths(n, first, toward, n_ref) below the uniform case (first n_ref < 1): out (n) gets
   w_k = sigma_(k+1) - sigma_k over their sum, sigma_k = expm1(beta t_k) / expm1(beta), t_k = k / n as
   np.linspace computes it (k (1 / n), and t_n = 1), reversed toward the end. Returns beta. */
double graded_widths(int n, double first, int n_ref, int toward_end, double *out) {
    double beta = grading_rate(first, n_ref), step = 1.0 / n, e = expm1(beta);
    double prev = expm1(beta * 0.0) / e;
    for (int k = 1; k <= n; k++) {
        double t = (k == n) ? 1.0 : (double)k * step + 0.0;
        double sig = expm1(beta * t) / e;
        out[k - 1] = sig - prev;
        prev = sig;
    }
    double total = numpy_sum(out, n);
    for (int k = 0; k < n; k++) out[k] /= total;
    if (toward_end)
        for (int k = 0; k < n / 2; k++) {
            double t = out[k];
            out[k] = out[n - 1 - k];
            out[n - 1 - k] = t;
        }
    return beta;
}

/* Distance from p to the segment [a, a + ab], as margins._segment_distances computes it. */
static double point_segment(double px, double py, double ax, double ay, double abx, double aby, double *o) {
    double apx = px - ax, apy = py - ay;
    double L2 = abx * abx + aby * aby;
    double t = (apx * abx + apy * aby) / (L2 > 1e-300 ? L2 : 1e-300);
    t = t > 0.0 ? t : 0.0;
    t = t < 1.0 ? t : 1.0;
    double rx = apx - t * abx, ry = apy - t * aby;
    *o = abx * apy - aby * apx;
    return sqrt(rx * rx + ry * ry);
}

static double segment_distance(const double *x, const double *y, int i, int j) {
    double P0x = x[i], P0y = y[i], P1x = x[i + 1], P1y = y[i + 1];
    double Q0x = x[j], Q0y = y[j], Q1x = x[j + 1], Q1y = y[j + 1];
    double qx = Q1x - Q0x, qy = Q1y - Q0y, px = P1x - P0x, py = P1y - P0y;
    double o0, o1, o2, o3;
    double d0 = point_segment(P0x, P0y, Q0x, Q0y, qx, qy, &o0);
    double d1 = point_segment(P1x, P1y, Q0x, Q0y, qx, qy, &o1);
    double d2 = point_segment(Q0x, Q0y, P0x, P0y, px, py, &o2);
    double d3 = point_segment(Q1x, Q1y, P0x, P0y, px, py, &o3);
    if (o0 * o1 < 0 && o2 * o3 < 0) return 0.0; /* the segments cross */
    double d = d0;
    if (d1 < d) d = d1;
    if (d2 < d) d = d2;
    if (d3 < d) d = d3;
    return d;
}

/* np.interp(t, s, v) for t in [s[start], s[stop]] (s nondecreasing): numpy's arithmetic, the
   interval searched from the chunk's start. (The chunks' circles only cull pairs: any centre
   inside its bound would give the same margin.) */
static double interp_in(const double *s, const double *v, int start, int stop, double t) {
    if (t >= s[stop]) return v[stop];
    int k = start;
    while (s[k + 1] <= t) k++;
    if (s[k] == t) return v[k];
    double slope = (v[k + 1] - v[k]) / (s[k + 1] - s[k]);
    return slope * (t - s[k]) + v[k];
}

/* Returns the capped margin; NAN where a knot is not finite or memory fails (the caller then
   computes it in Python, whose answer there this does not mirror). */
double self_contact_margin(int n, const double *s, const double *x, const double *y, double gap, double cap) {
    for (int i = 0; i < n; i++)
        if (!isfinite(s[i]) || !isfinite(x[i]) || !isfinite(y[i])) return NAN;
    if (n < 3) return cap;
    int nseg = n - 1;
    int *start = malloc(sizeof(int) * (size_t)nseg * 2);
    double *cc = malloc(sizeof(double) * (size_t)nseg * 3);
    if (!start || !cc) {
        free(start);
        free(cc);
        return NAN;
    }
    int *stop = start + nseg;
    double *cx = cc, *cy = cc + nseg, *rad = cc + 2 * nseg;
    int m = 0;
    for (int i = 0; i < nseg; i++)
        if (i == 0 || floor(s[i]) != floor(s[i - 1])) start[m++] = i;
    for (int k = 0; k < m; k++) {
        stop[k] = (k + 1 < m) ? start[k + 1] : n - 1;
        double s_mid = 0.5 * (s[start[k]] + s[stop[k]]);
        cx[k] = interp_in(s, x, start[k], stop[k], s_mid);
        cy[k] = interp_in(s, y, start[k], stop[k], s_mid);
        rad[k] = 0.5 * (s[stop[k]] - s[start[k]]);
    }
    double best = cap;
    for (int a = 0; a < m; a++) {
        for (int b = 0; b < m; b++) {
            if (!(s[stop[b] - 1] - s[start[a] + 1] > gap)) continue;
            double reach = rad[a] + rad[b] + (1.0 + cap);
            double dx = cx[a] - cx[b], dy = cy[a] - cy[b];
            if (!(dx * dx + dy * dy < reach * reach)) continue;
            for (int i = start[a]; i < stop[a]; i++) {
                for (int j = start[b]; j < stop[b]; j++) {
                    if (!(s[j] - s[i + 1] > gap)) continue;
                    double mx = 0.5 * (x[i] + x[i + 1]) - 0.5 * (x[j] + x[j + 1]);
                    double my = 0.5 * (y[i] + y[i + 1]) - 0.5 * (y[j] + y[j + 1]);
                    double r = 0.5 * hypot(x[i + 1] - x[i], y[i + 1] - y[i]) +
                               0.5 * hypot(x[j + 1] - x[j], y[j + 1] - y[j]) + (1.0 + cap);
                    if (!(mx * mx + my * my < r * r)) continue;
                    double d = segment_distance(x, y, i, j) - 1.0;
                    if (d < best) best = d;
                }
            }
        }
    }
    free(start);
    free(cc);
    return best < cap ? best : cap;
}

/* The columns s, x, y, th, kappa, nx, ny (rows of out, n nodes each) of a route solution's path,
   as capstan_ocp.route_paths._phase_parts computes them from its outputs v, its parameters p and its
   nodes sigma (all phases' in turn). table holds ROUTE_PATH_ROW ints a phase:
   kind (0 arm, 1 arc), its nodes m, and offsets into v of its s0 and L; then
     an arm: of x, y, th, kappa (m each), nx and ny;
     an arc: of wrap, alpha0, n1 and n2 (m each), and into p of its pulley's cx, cy, R and sigma.
   Along the phase s = s0 + L sigma_k; an arm's state is copied, its force constant; an arc lies on
   its pulley, alpha_k = alpha0 - (sigma wrap) sigma_k, th = alpha - sigma pi / 2, kappa = -sigma / R,
   and its force (n1, n2) in the frame of the tangent is turned by th. */
#define ROUTE_PATH_ROW 14
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void route_path(int n_phases, const int *table, const double *v, const double *p, const double *sigma, int n,
                double *out) {
    double *s = out, *x = out + n, *y = out + 2 * n, *th = out + 3 * n, *ka = out + 4 * n, *nx = out + 5 * n,
           *ny = out + 6 * n;
    int at = 0;
    for (int ip = 0; ip < n_phases; ip++) {
        const int *t = table + ROUTE_PATH_ROW * ip;
        int m = t[1];
        double s0 = v[t[2]], L = v[t[3]];
        const double *sg = sigma + at;
        for (int k = 0; k < m; k++) s[at + k] = s0 + L * sg[k];
        if (t[0] == 0) {
            const double *ax = v + t[4], *ay = v + t[5], *ath = v + t[6], *aka = v + t[7];
            double fx = v[t[8]], fy = v[t[9]];
            for (int k = 0; k < m; k++) {
                x[at + k] = ax[k];
                y[at + k] = ay[k];
                th[at + k] = ath[k];
                ka[at + k] = aka[k];
                nx[at + k] = fx;
                ny[at + k] = fy;
            }
        } else {
            double wrap = v[t[4]], alpha0 = v[t[5]];
            const double *n1 = v + t[6], *n2 = v + t[7];
            double cx = p[t[10]], cy = p[t[11]], R = p[t[12]], sq = p[t[13]];
            double turn = sq * wrap, quarter = sq * M_PI / 2, kappa = -sq / R;
            for (int k = 0; k < m; k++) {
                double alpha = alpha0 - turn * sg[k];
                double tk = alpha - quarter, c = cos(tk), sn = sin(tk);
                x[at + k] = cx + R * cos(alpha);
                y[at + k] = cy + R * sin(alpha);
                th[at + k] = tk;
                ka[at + k] = kappa;
                nx[at + k] = n1[k] * c - n2[k] * sn;
                ny[at + k] = n1[k] * sn + n2[k] * c;
            }
        }
        at += m;
    }
}

/* out (rows by m) = the sums of capstan_ocp.layout.interp_columns on collocation nodes: row r at new
   node j is sum_q A[r, i_j K + q] W[j, q] over q = 0 .. K, added in that order from the first term,
   as numpy's (A[:, q + i K] * W.T).sum(axis=1) adds over its middle axis. A is rows by cols, W is
   m by K + 1 (the Lagrange weights at each new node), i the interval of each new node. */
void interp_gather(int rows, int cols, const double *A, int m, const int64_t *i, int K, const double *W,
                   double *out) {
    for (int r = 0; r < rows; r++) {
        const double *a = A + (long)r * cols;
        double *o = out + (long)r * m;
        for (int j = 0; j < m; j++) {
            const double *aj = a + i[j] * K, *w = W + (long)j * (K + 1);
            double acc = aj[0] * w[0];
            for (int q = 1; q <= K; q++) acc += aj[q] * w[q];
            o[j] = acc;
        }
    }
}
