/* linalg.h - private: small dense linear algebra on row-major arrays.
 * Sizes are small (<= VVS__LA_MAX); nothing allocates. */
#ifndef VVS_LINALG_H
#define VVS_LINALG_H

#include "vvs/types.h"
#include "vvs/error.h"

#define VVS__LA_MAX 16 /* largest system the helpers accept */

/* In-place Cholesky A = L L^T of the n x n SPD matrix a (leading dimension
 * lda); the lower triangle receives L.  VVS_ERR_SINGULAR if a pivot is not
 * positive beyond a relative threshold. */
vvs_err vvs__chol(int32_t n, vvs_real *a, int32_t lda);
/* Solve L L^T x = b in place (b becomes x). */
void vvs__chol_solve(int32_t n, const vvs_real *l, int32_t lda, vvs_real *b);
/* inv = (L L^T)^-1, full n x n (leading dimension ldi). */
void vvs__chol_inverse(int32_t n, const vvs_real *l, int32_t lda, vvs_real *inv, int32_t ldi);

/* Eigen-decomposition of a symmetric n x n matrix by cyclic Jacobi.  a is
 * destroyed; w receives eigenvalues in descending order, v (may be NULL,
 * leading dimension ldv) the eigenvectors as COLUMNS. */
vvs_err vvs__sym_eig(int32_t n, vvs_real *a, int32_t lda, vvs_real *w, vvs_real *v, int32_t ldv);


/* Unit eigenvector of the smallest eigenvalue of the symmetric n x n
 * matrix a (upper triangle used, a destroyed, n <= 12).  VVS_ERR_DEGENERATE
 * when the null space is (numerically) more than one-dimensional. */
vvs_err vvs__null_vector(int32_t n, vvs_real *a, vvs_real *out);

/* 1-norm condition number of the SPD matrix a scaled to unit diagonal,
 * given its inverse ainv (both n x n, leading dimension n). */
vvs_real vvs__scaled_cond_inv(int32_t n, const vvs_real *a, const vvs_real *ainv);

/* 3x3 helpers */
void vvs__mat3_mul(const vvs_mat3 *a, const vvs_mat3 *b, vvs_mat3 *out);
void vvs__mat3_transpose(const vvs_mat3 *a, vvs_mat3 *out);
vvs_real vvs__mat3_det(const vvs_mat3 *a);
/* Nearest rotation (polar factor) of a 3x3 matrix with positive
 * determinant; VVS_ERR_DEGENERATE if singular. */
vvs_err vvs__mat3_nearest_rotation(const vvs_mat3 *m, vvs_mat3 *r);

#endif /* VVS_LINALG_H */
