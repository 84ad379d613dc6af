/* linalg: the few dense operations the core needs, on matrices of at most
 * DS_LA_MAX rows (the largest is the augmented exponential of the tool
 * model, 2*3 + 4 = 10) except for the eigenvalues, which take any n.
 * Row-major, caller-owned storage. */
#ifndef DS_CORE_LINALG_H
#define DS_CORE_LINALG_H

enum { DS_LA_MAX = 12 };

/* Solves A x = b in place (b becomes x) for k right-hand sides stored as the
 * columns of the n-by-k row-major matrix B.  A is destroyed.  Returns 0, or
 * -1 if A is singular to working precision. */
int ds_la_solve(int n, double *A, int k, double *B);

/* E = exp(A) for an n-by-n matrix, by scaling and squaring with a Taylor
 * series (accurate to a few ulps for the small, moderately sized matrices of
 * one integrator step). */
void ds_la_expm(int n, const double *A, double *E);

/* C = A B for n-by-n matrices (C must not alias A or B). */
void ds_la_matmul(int n, const double *A, const double *B, double *C);

/* Eigenvalues (wr[k] + i wi[k]) of a real n-by-n matrix: balancing, then
 * reduction to Hessenberg form by stabilised elimination and the shifted QR
 * algorithm with Francis double steps (after EISPACK's balanc, elmhes and
 * hqr, Wilkinson and Reinsch).  A is destroyed.  A complex pair comes out
 * as two consecutive entries, positive imaginary part first.  Returns 0, or
 * -1 if the QR iteration did not converge (30 iterations per eigenvalue). */
int ds_la_eigenvalues(int n, double *A, double *wr, double *wi);

#endif
