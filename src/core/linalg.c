/* linalg: Gaussian elimination with partial pivoting, matrix exponential. */
#include "linalg.h"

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
                double t = A[col * n + c]; A[col * n + c] = A[piv * n + c]; A[piv * n + c] = t;
            }
            for (int c = 0; c < k; c++) {
                double t = B[col * k + c]; B[col * k + c] = B[piv * k + c]; B[piv * k + c] = t;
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

void ds_la_matmul(int n, const double *A, const double *B, double *C) {
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int l = 0; l < n; l++) s += A[i * n + l] * B[l * n + j];
            C[i * n + j] = s;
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
