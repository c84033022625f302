#pragma once
/// @file Private to src/mateq: the LAPACK routines the layer calls, declared as gfortran exports
/// them (column-major, every argument by pointer, hidden lengths of CHARACTER arguments last).
#include <cstddef>

namespace maglev::mateq::lapack {

using Logical = int;  ///< Fortran LOGICAL (gfortran: 4 bytes)
using SelectReal = Logical (*)(const double* wr, const double* wi);
using SelectPencil = Logical (*)(const double* ar, const double* ai, const double* b);

extern "C" {
void dgees_(const char* jobvs, const char* sort, SelectReal select, const int* n, double* a,
            const int* lda, int* sdim, double* wr, double* wi, double* vs, const int* ldvs,
            double* work, const int* lwork, Logical* bwork, int* info, std::size_t len_jobvs,
            std::size_t len_sort);
void dtrsen_(const char* job, const char* compq, const Logical* select, const int* n, double* t,
             const int* ldt, double* q, const int* ldq, double* wr, double* wi, int* m, double* s,
             double* sep, double* work, const int* lwork, int* iwork, const int* liwork, int* info,
             std::size_t len_job, std::size_t len_compq);
void dgges_(const char* jobvsl, const char* jobvsr, const char* sort, SelectPencil selctg,
            const int* n, double* a, const int* lda, double* b, const int* ldb, int* sdim,
            double* alphar, double* alphai, double* beta, double* vsl, const int* ldvsl,
            double* vsr, const int* ldvsr, double* work, const int* lwork, Logical* bwork,
            int* info, std::size_t len_jobvsl, std::size_t len_jobvsr, std::size_t len_sort);
void dtgsen_(const int* ijob, const Logical* wantq, const Logical* wantz, const Logical* select,
             const int* n, double* a, const int* lda, double* b, const int* ldb, double* alphar,
             double* alphai, double* beta, double* q, const int* ldq, double* z, const int* ldz,
             int* m, double* pl, double* pr, double* dif, double* work, const int* lwork,
             int* iwork, const int* liwork, int* info);
void dlanv2_(double* a, double* b, double* c, double* d, double* rt1r, double* rt1i, double* rt2r,
             double* rt2i, double* cs, double* sn);
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm,
             double* rcond, double* work, int* iwork, int* info, std::size_t len_norm);
void dtrsyl_(const char* trana, const char* tranb, const int* isgn, const int* m, const int* n,
             const double* a, const int* lda, const double* b, const int* ldb, double* c,
             const int* ldc, double* scale, int* info, std::size_t len_trana,
             std::size_t len_tranb);
void dgeqlf_(const int* m, const int* n, double* a, const int* lda, double* tau, double* work,
             const int* lwork, int* info);
void dormql_(const char* side, const char* trans, const int* m, const int* n, const int* k,
             const double* a, const int* lda, const double* tau, double* c, const int* ldc,
             double* work, const int* lwork, int* info, std::size_t len_side,
             std::size_t len_trans);
void dlacn2_(const int* n, double* v, double* x, int* isgn, double* est, int* kase, int* isave);
}

}  // namespace maglev::mateq::lapack
