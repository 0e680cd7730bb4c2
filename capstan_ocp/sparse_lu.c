/* Sparse LU factorisation of a Newton step's Jacobian (capstan_ocp.sparse_lu).

   P A Q = L U, with A square in compressed columns (CSC, 0-based), Q a fill-reducing column order
   given by the caller, P chosen by partial pivoting, L unit lower triangular and U upper.

   lu_factor    the left-looking factorisation of Gilbert and Peierls (as CSparse's cs_lu): column k
                of L and U is the sparse triangular solve L x = A(:, q[k]) over the reach of the
                column in the graph of L (a depth-first search), then the pivot, the largest |x_i|
                among the rows not yet pivotal;
   lu_refactor  the same elimination on the patterns, orders and pivots of the last lu_factor (as
                KLU's refactorisation): no search, no pivot choice; it reports a pivot smaller than
                REFACTOR_TOL times the largest entry of its column below it, and the caller then
                factorises afresh;
   lu_solve     x = Q U^-1 L^-1 P b;
   norm_inf     the step's and the residual's max-norm, as capstan_ocp.newton._norm_inf.

   Storage: column k of L holds its pivot (1.0) first, its rows by elimination step after lu_factor
   returns; column k of U holds the earlier steps it depends on in the topological order of the
   solve that found them, then its diagonal last. */
#include <math.h>

/* Depth-first search from row j in the graph of L (CSparse's cs_dfs, non-recursive). Rows already
   pivotal lead on to the rows of their column of L; mark[i] == stamp marks a row visited. */
static int reach_from(int j, const int *Lp, const int *Li, int top, int *xi, int *pstack, const int *pinv,
                      int *mark, int stamp) {
    int head = 0;
    xi[0] = j;
    while (head >= 0) {
        j = xi[head];
        int J = pinv[j];
        if (mark[j] != stamp) {
            mark[j] = stamp;
            pstack[head] = (J < 0) ? 0 : Lp[J] + 1; /* (skip the pivot, stored first) */
        }
        int done = 1, end = (J < 0) ? 0 : Lp[J + 1];
        for (int p = pstack[head]; p < end; p++) {
            int i = Li[p];
            if (mark[i] == stamp) continue;
            pstack[head] = p;
            xi[++head] = i;
            done = 0;
            break;
        }
        if (done) {
            head--;
            xi[--top] = j;
        }
    }
    return top;
}

/* Returns 0; -1 for a zero pivot (A singular to working precision); -2 when L or U would exceed
   lmax or umax entries (the caller grows them and calls again). Work: xi (2n), pstack (n), x (n),
   mark (n). */
int lu_factor(int n, const int *Ap, const int *Ai, const double *Ax, const int *q,
              int *Lp, int *Li, double *Lx, int *Up, int *Ui, double *Ux, int *pinv, int lmax, int umax,
              int *xi, int *pstack, double *x, int *mark) {
    int lnz = 0, unz = 0;
    for (int i = 0; i < n; i++) {
        pinv[i] = -1;
        x[i] = 0.0;
        mark[i] = -1;
    }
    for (int k = 0; k < n; k++) {
        Lp[k] = lnz;
        Up[k] = unz;
        if (lnz + n > lmax || unz + n > umax) return -2;
        int col = q[k], top = n;
        for (int p = Ap[col]; p < Ap[col + 1]; p++)
            if (mark[Ai[p]] != k) top = reach_from(Ai[p], Lp, Li, top, xi, pstack, pinv, mark, k);
        for (int p = Ap[col]; p < Ap[col + 1]; p++) x[Ai[p]] = Ax[p];
        for (int px = top; px < n; px++) { /* L x = A(:, col), in topological order */
            int J = pinv[xi[px]];
            if (J < 0) continue;
            double xj = x[xi[px]];
            for (int p = Lp[J] + 1; p < Lp[J + 1]; p++) x[Li[p]] -= Lx[p] * xj;
        }
        int ipiv = -1;
        double big = -1.0;
        for (int px = top; px < n; px++) {
            int i = xi[px];
            if (pinv[i] < 0) {
                if (fabs(x[i]) > big) {
                    big = fabs(x[i]);
                    ipiv = i;
                }
            } else {
                Ui[unz] = pinv[i];
                Ux[unz++] = x[i];
            }
        }
        if (ipiv < 0 || !(big > 0.0)) return -1; /* (a NaN entry fails here too) */
        double pivot = x[ipiv];
        Ui[unz] = k;
        Ux[unz++] = pivot;
        pinv[ipiv] = k;
        Li[lnz] = ipiv;
        Lx[lnz++] = 1.0;
        for (int px = top; px < n; px++) {
            int i = xi[px];
            if (pinv[i] < 0) {
                Li[lnz] = i;
                Lx[lnz++] = x[i] / pivot;
            }
            x[i] = 0.0;
        }
    }
    Lp[n] = lnz;
    Up[n] = unz;
    for (int p = 0; p < lnz; p++) Li[p] = pinv[Li[p]]; /* L's rows by elimination step */
    return 0;
}

/* Returns 0, or 1 where a pivot fails |u_kk| >= tol max_i |l_ik u_kk| (or is not finite): the factors are
   then incomplete, and lu_factor must run. Work: x (n), indexed by elimination step. */
int lu_refactor(int n, const int *Ap, const int *Ai, const double *Ax, const int *q, const int *pinv, double tol,
                const int *Lp, const int *Li, double *Lx, const int *Up, const int *Ui, double *Ux, double *x) {
    for (int k = 0; k < n; k++) {
        int col = q[k];
        for (int p = Up[k]; p < Up[k + 1]; p++) x[Ui[p]] = 0.0;
        for (int p = Lp[k]; p < Lp[k + 1]; p++) x[Li[p]] = 0.0;
        for (int p = Ap[col]; p < Ap[col + 1]; p++) x[pinv[Ai[p]]] = Ax[p];
        for (int p = Up[k]; p < Up[k + 1] - 1; p++) {
            int J = Ui[p];
            double xj = x[J];
            Ux[p] = xj;
            for (int r = Lp[J] + 1; r < Lp[J + 1]; r++) x[Li[r]] -= Lx[r] * xj;
        }
        double pivot = x[k], big = 0.0;
        for (int r = Lp[k] + 1; r < Lp[k + 1]; r++)
            if (fabs(x[Li[r]]) > big) big = fabs(x[Li[r]]);
        if (!(fabs(pivot) >= tol * big) || !(fabs(pivot) > 0.0) || !isfinite(pivot)) return 1;
        Ux[Up[k + 1] - 1] = pivot;
        for (int r = Lp[k] + 1; r < Lp[k + 1]; r++) Lx[r] = x[Li[r]] / pivot;
    }
    return 0;
}

/* x = Q U^-1 L^-1 P b. Work: w (n). */
void lu_solve(int n, const int *q, const int *pinv, const int *Lp, const int *Li, const double *Lx,
              const int *Up, const int *Ui, const double *Ux, const double *b, double *x, double *w) {
    for (int i = 0; i < n; i++) w[pinv[i]] = b[i];
    for (int k = 0; k < n; k++) {
        double t = w[k];
        for (int p = Lp[k] + 1; p < Lp[k + 1]; p++) w[Li[p]] -= Lx[p] * t;
    }
    for (int k = n - 1; k >= 0; k--) {
        double t = w[k] / Ux[Up[k + 1] - 1];
        w[k] = t;
        for (int p = Up[k]; p < Up[k + 1] - 1; p++) w[Ui[p]] -= Ux[p] * t;
    }
    for (int k = 0; k < n; k++) x[q[k]] = w[k];
}

/* max |x_i| over the entries that are not NaN, 0 where there are none: numpy's
   fmax.reduce(abs(x), initial=0), which is CasADi's casadi_norm_inf (a comparison with NaN is
   false, so a NaN entry is skipped; a max picks one of the values, so the order does not matter). */
double norm_inf(int n, const double *x) {
    double m = 0.0;
    for (int i = 0; i < n; i++) {
        double a = fabs(x[i]);
        if (a > m) m = a;
    }
    return m;
}
