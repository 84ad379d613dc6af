/* linalg: Gaussian elimination with partial pivoting, matrix exponential. */
#include "linalg.h"

#include <float.h>
#include <math.h>
#include <string.h>

int ds_la_solve(int n, double *A, int k, double *B) {
    for (int col = 0; col < n; col++) {
        int piv = col;
        for (int r = col + 1; r < n; r++)
            if (fabs(A[r * n + col]) > fabs(A[piv * n + col])) piv = r;
        double scale = 0.0;
        for (int c = 0; c < n; c++) scale = fmax(scale, fabs(A[piv * n + c]));
        if (scale == 0.0 || fabs(A[piv * n + col]) <= 1e-14 * scale) return -1;
        if (piv != col) {
            for (int c = 0; c < n; c++) {
                double t = A[col * n + c];
                A[col * n + c] = A[piv * n + c];
                A[piv * n + c] = t;
            }
            for (int c = 0; c < k; c++) {
                double t = B[col * k + c];
                B[col * k + c] = B[piv * k + c];
                B[piv * k + c] = t;
            }
        }
        for (int r = col + 1; r < n; r++) {
            double f = A[r * n + col] / A[col * n + col];
            if (f == 0.0) continue;
            for (int c = col; c < n; c++) A[r * n + c] -= f * A[col * n + c];
            for (int c = 0; c < k; c++) B[r * k + c] -= f * B[col * k + c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        for (int c = 0; c < k; c++) {
            double s = B[r * k + c];
            for (int j = r + 1; j < n; j++) s -= A[r * n + j] * B[j * k + c];
            B[r * k + c] = s / A[r * n + r];
        }
    }
    return 0;
}

/* Row i of C is the sum over l of A(i, l) times row l of B, added in the
 * order of l: every entry gets the sum of the inner-product form, 0 + a_i0
 * b_0j + a_i1 b_1j + ..., to the bit, but the inner loop runs along rows
 * (it vectorises).  A zero A(i, l) is skipped: with finite B its products
 * are zeros, and adding a zero to a sum that started at +0 leaves it as it
 * is (the augmented matrices of the propagators are mostly zeros). */
void ds_la_matmul(int n, const double *A, const double *B, double *C) {
    for (int i = 0; i < n; i++) {
        double *c = C + i * n;
        for (int j = 0; j < n; j++) c[j] = 0.0;
        for (int l = 0; l < n; l++) {
            const double a = A[i * n + l];
            if (a == 0.0) continue;
            const double *b = B + l * n;
            for (int j = 0; j < n; j++) c[j] += a * b[j];
        }
    }
}

void ds_la_expm(int n, const double *A, double *E) {
    double norm = 0.0; /* infinity norm */
    for (int i = 0; i < n; i++) {
        double row = 0.0;
        for (int j = 0; j < n; j++) row += fabs(A[i * n + j]);
        norm = fmax(norm, row);
    }
    /* scale so that ||A/2^s|| <= 1/2: 20 Taylor terms then reach ~1e-19 */
    int s = 0;
    while (norm > 0.5 && s < 60) {
        norm *= 0.5;
        s++;
    }
    double scale = ldexp(1.0, -s);
    double X[DS_LA_MAX * DS_LA_MAX], term[DS_LA_MAX * DS_LA_MAX], tmp[DS_LA_MAX * DS_LA_MAX];
    int nn = n * n;
    for (int i = 0; i < nn; i++) X[i] = A[i] * scale;
    memset(E, 0, sizeof(double) * (size_t)nn);
    memset(term, 0, sizeof term);
    for (int i = 0; i < n; i++) E[i * n + i] = term[i * n + i] = 1.0;
    for (int k = 1; k <= 20; k++) {
        ds_la_matmul(n, term, X, tmp);
        for (int i = 0; i < nn; i++) {
            term[i] = tmp[i] / (double)k;
            E[i] += term[i];
        }
    }
    for (int k = 0; k < s; k++) {
        ds_la_matmul(n, E, E, tmp);
        memcpy(E, tmp, sizeof(double) * (size_t)nn);
    }
}

/* ---- eigenvalues ---------------------------------------------------------
 * The three classical steps, 1-based inside (H(i, j) is a[i-1][j-1]) so that
 * the index arithmetic reads as in the published algorithms. */
#define H(i, j) A[((i)-1) * n + ((j)-1)]

/* Scales rows and columns by powers of 2 until their norms are comparable:
 * a similarity transform that leaves the eigenvalues exact and makes QR's
 * rounding relative to the balanced norm, not to the largest entry. */
static void balance(int n, double *A) {
    const double radix = 2.0, radix2 = radix * radix;
    int done = 0;
    while (!done) {
        done = 1;
        for (int i = 1; i <= n; i++) {
            double r = 0.0, c = 0.0;
            for (int j = 1; j <= n; j++)
                if (j != i) {
                    c += fabs(H(j, i));
                    r += fabs(H(i, j));
                }
            if (c == 0.0 || r == 0.0) continue;
            double g = r / radix, f = 1.0, s = c + r;
            while (c < g) {
                f *= radix;
                c *= radix2;
            }
            g = r * radix;
            while (c > g) {
                f /= radix;
                c /= radix2;
            }
            if ((c + r) / f < 0.95 * s) {
                done = 0;
                for (int j = 1; j <= n; j++) H(i, j) /= f;
                for (int j = 1; j <= n; j++) H(j, i) *= f;
            }
        }
    }
}

/* Reduction to upper Hessenberg form by elimination with row pivoting. */
static void hessenberg(int n, double *A) {
    for (int m = 2; m < n; m++) {
        double x = 0.0;
        int piv = m;
        for (int j = m; j <= n; j++)
            if (fabs(H(j, m - 1)) > fabs(x)) {
                x = H(j, m - 1);
                piv = j;
            }
        if (piv != m) {
            for (int j = m - 1; j <= n; j++) {
                double t = H(piv, j);
                H(piv, j) = H(m, j);
                H(m, j) = t;
            }
            for (int j = 1; j <= n; j++) {
                double t = H(j, piv);
                H(j, piv) = H(j, m);
                H(j, m) = t;
            }
        }
        if (x == 0.0) continue;
        for (int i = m + 1; i <= n; i++) {
            double y = H(i, m - 1);
            if (y == 0.0) continue;
            y /= x;
            H(i, m - 1) = 0.0; /* the multiplier is not kept: QR needs a clean form */
            for (int j = m; j <= n; j++) H(i, j) -= y * H(m, j);
            for (int j = 1; j <= n; j++) H(j, m) += y * H(j, i);
        }
    }
}

/* Eigenvalues of an upper Hessenberg matrix by the shifted QR algorithm. */
static int hessenberg_qr(int n, double *A, double *wr, double *wi) {
    double anorm = 0.0;
    for (int i = 1; i <= n; i++)
        for (int j = (i > 1 ? i - 1 : 1); j <= n; j++) anorm += fabs(H(i, j));
    int nn = n, l = 1;
    double t = 0.0; /* accumulated exceptional shifts */
    while (nn >= 1) {
        int its = 0;
        do {
            /* look for a negligible subdiagonal element */
            for (l = nn; l >= 2; l--) {
                double s = fabs(H(l - 1, l - 1)) + fabs(H(l, l));
                if (s == 0.0) s = anorm;
                if (fabs(H(l, l - 1)) <= DBL_EPSILON * s) {
                    H(l, l - 1) = 0.0;
                    break;
                }
            }
            double x = H(nn, nn);
            if (l == nn) { /* one root found */
                wr[nn - 1] = x + t;
                wi[nn - 1] = 0.0;
                nn--;
                continue;
            }
            double y = H(nn - 1, nn - 1), w = H(nn, nn - 1) * H(nn - 1, nn);
            if (l == nn - 1) { /* two roots found */
                double p = 0.5 * (y - x), q = p * p + w, z = sqrt(fabs(q));
                x += t;
                if (q >= 0.0) { /* a real pair */
                    z = p + copysign(z, p);
                    wr[nn - 2] = wr[nn - 1] = x + z;
                    if (z != 0.0) wr[nn - 1] = x - w / z;
                    wi[nn - 2] = wi[nn - 1] = 0.0;
                } else { /* a complex pair */
                    wr[nn - 2] = wr[nn - 1] = x + p;
                    wi[nn - 2] = z;
                    wi[nn - 1] = -z;
                }
                nn -= 2;
                continue;
            }
            if (its == 30) return -1;
            if (its == 10 || its == 20) { /* exceptional shift */
                t += x;
                for (int i = 1; i <= nn; i++) H(i, i) -= x;
                double s = fabs(H(nn, nn - 1)) + fabs(H(nn - 1, nn - 2));
                y = x = 0.75 * s;
                w = -0.4375 * s * s;
            }
            its++;
            /* form the shift and look for two consecutive small subdiagonals */
            int m;
            double p = 0.0, q = 0.0, r = 0.0, z = 0.0;
            for (m = nn - 2; m >= l; m--) {
                z = H(m, m);
                r = x - z;
                double s = y - z;
                p = (r * s - w) / H(m + 1, m) + H(m, m + 1);
                q = H(m + 1, m + 1) - z - r - s;
                r = H(m + 2, m + 1);
                s = fabs(p) + fabs(q) + fabs(r);
                p /= s;
                q /= s;
                r /= s;
                if (m == l) break;
                double u = fabs(H(m, m - 1)) * (fabs(q) + fabs(r));
                double v = fabs(p) * (fabs(H(m - 1, m - 1)) + fabs(z) + fabs(H(m + 1, m + 1)));
                if (u <= DBL_EPSILON * v) break;
            }
            for (int i = m + 2; i <= nn; i++) {
                H(i, i - 2) = 0.0;
                if (i != m + 2) H(i, i - 3) = 0.0;
            }
            /* double QR step on rows l..nn and columns m..nn */
            for (int k = m; k <= nn - 1; k++) {
                if (k != m) {
                    p = H(k, k - 1);
                    q = H(k + 1, k - 1);
                    r = (k != nn - 1) ? H(k + 2, k - 1) : 0.0;
                    x = fabs(p) + fabs(q) + fabs(r);
                    if (x != 0.0) {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                double s = copysign(sqrt(p * p + q * q + r * r), p);
                if (s == 0.0) continue;
                if (k == m) {
                    if (l != m) H(k, k - 1) = -H(k, k - 1);
                } else {
                    H(k, k - 1) = -s * x;
                }
                p += s;
                x = p / s;
                y = q / s;
                z = r / s;
                q /= p;
                r /= p;
                for (int j = k; j <= nn; j++) { /* row modification */
                    p = H(k, j) + q * H(k + 1, j);
                    if (k != nn - 1) {
                        p += r * H(k + 2, j);
                        H(k + 2, j) -= p * z;
                    }
                    H(k + 1, j) -= p * y;
                    H(k, j) -= p * x;
                }
                int mmin = nn < k + 3 ? nn : k + 3;
                for (int i = l; i <= mmin; i++) { /* column modification */
                    p = x * H(i, k) + y * H(i, k + 1);
                    if (k != nn - 1) {
                        p += z * H(i, k + 2);
                        H(i, k + 2) -= p * r;
                    }
                    H(i, k + 1) -= p * q;
                    H(i, k) -= p;
                }
            }
        } while (l < nn - 1);
    }
    return 0;
}
#undef H

int ds_la_eigenvalues(int n, double *A, double *wr, double *wi) {
    if (n <= 0) return 0;
    balance(n, A);
    hessenberg(n, A);
    return hessenberg_qr(n, A, wr, wi);
}
