/* Factorizes a symmetric positive definite Matrix Market matrix with SuiteSparse CHOLMOD
 * (the peer of faer's sparse Cholesky in crates/sim/benches/newton_iteration.rs, issue 6).
 *
 *   cholmod_factor MATRIX.mtx [ORDERINGS] [REPS] [PERM]
 *
 * ORDERINGS: comma-separated, any of amd, metis, nesdis, natural, given (default amd,metis);
 * "given" reads PERM (one 0-based index a line, perm[new] = old, CHOLMOD's Perm convention).
 * REPS: numeric factorizations per ordering (default 1; the minimum time is reported).
 * The matrix is read once. For each ordering: cholmod_l_analyze (ordering + symbolic, one
 * method, postordered) and cholmod_l_factorize, each timed with clock_gettime(MONOTONIC),
 * then one solve of A x = A 1 outside the timings as a check. One JSON object a line on
 * stdout: factor_nnz_exact is Common->lnz (nnz(L) of the "pure" factor, no amalgamation
 * zeros), factor_nnz_stored is the length of L->x (L->xsize for a supernodal factor, the
 * sum of L->nz for a simplicial one; faer's symbolic.len_val() counts the same way),
 * flops is Common->fl (LL' flop count of the analysis). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include <cholmod.h>

/* OpenBLAS's own queries (libopenblas); CHOLMOD calls BLAS through libblas.so.3, which
 * Debian's alternatives point at the same OpenBLAS. */
extern int openblas_get_num_threads(void);
extern char *openblas_get_config(void);
extern char *openblas_get_corename(void);

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double) t.tv_sec + 1e-9 * (double) t.tv_nsec;
}

/* CPU seconds of the process, all threads together (user + system). */
static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double) t.tv_sec + 1e-9 * (double) t.tv_nsec;
}

static SuiteSparse_long *read_perm(const char *path, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) return NULL;
    SuiteSparse_long *p = malloc(n * sizeof *p);
    size_t k = 0;
    long long v;
    while (p && k < n && fscanf(f, "%lld", &v) == 1) p[k++] = (SuiteSparse_long) v;
    fclose(f);
    if (k != n) { free(p); return NULL; }
    return p;
}

static const char *env_or(const char *name, const char *dflt)
{
    const char *v = getenv(name);
    return v ? v : dflt;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s MATRIX.mtx [amd,metis,nesdis,natural,given] [REPS] [PERM]\n", argv[0]);
        return 2;
    }
    const char *orderings = argc > 2 ? argv[2] : "amd,metis";
    int reps = argc > 3 ? atoi(argv[3]) : 1;
    if (reps < 1) reps = 1;
    const char *perm_path = argc > 4 ? argv[4] : NULL;

    cholmod_common c;
    cholmod_l_start(&c);
    FILE *f = fopen(argv[1], "r");
    if (!f) { perror(argv[1]); return 1; }
    double t = now();
    cholmod_sparse *A = cholmod_l_read_sparse(f, &c);
    double t_read = now() - t;
    fclose(f);
    if (!A) { fprintf(stderr, "cholmod_l_read_sparse failed (status %d)\n", c.status); return 1; }
    size_t n = A->nrow;
    fprintf(stderr, "read %s: n %zu, nnz %ld, stype %d, %.1f s\n", argv[1], n,
            (long) cholmod_l_nnz(A, &c), A->stype, t_read);
    printf("{\"kind\":\"env\",\"cholmod\":\"%d.%d.%d\",\"openblas_config\":\"%s\",\"openblas_core\":\"%s\","
           "\"openblas_threads\":%d,\"OPENBLAS_NUM_THREADS\":\"%s\",\"OMP_NUM_THREADS\":\"%s\","
           "\"OPENBLAS_CORETYPE\":\"%s\",\"n\":%zu,\"a_nnz\":%ld,\"read_s\":%.3f}\n",
           CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION,
           openblas_get_config(), openblas_get_corename(), openblas_get_num_threads(),
           env_or("OPENBLAS_NUM_THREADS", "unset"), env_or("OMP_NUM_THREADS", "unset"),
           env_or("OPENBLAS_CORETYPE", "unset"), n, (long) cholmod_l_nnz(A, &c), t_read);
    fflush(stdout);

    /* check right-hand side b = A * 1 */
    cholmod_dense *ones = cholmod_l_ones(n, 1, CHOLMOD_REAL, &c);
    cholmod_dense *b = cholmod_l_zeros(n, 1, CHOLMOD_REAL, &c);
    double alpha[2] = {1, 0}, beta[2] = {0, 0};
    cholmod_l_sdmult(A, 0, alpha, beta, ones, b, &c);

    char *list = strdup(orderings);
    for (char *name = strtok(list, ","); name; name = strtok(NULL, ",")) {
        int ord;
        if (!strcmp(name, "amd")) ord = CHOLMOD_AMD;
        else if (!strcmp(name, "metis")) ord = CHOLMOD_METIS;
        else if (!strcmp(name, "nesdis")) ord = CHOLMOD_NESDIS;
        else if (!strcmp(name, "natural")) ord = CHOLMOD_NATURAL;
        else if (!strcmp(name, "given")) ord = CHOLMOD_GIVEN;
        else { printf("{\"ordering\":\"%s\",\"error\":\"unknown ordering\"}\n", name); continue; }
        SuiteSparse_long *perm = NULL;
        if (ord == CHOLMOD_GIVEN) {
            perm = perm_path ? read_perm(perm_path, n) : NULL;
            if (!perm) { printf("{\"ordering\":\"given\",\"error\":\"no permutation of length %zu\"}\n", n); continue; }
        }
        cholmod_l_defaults(&c);
        c.nmethods = 1;
        c.method[0].ordering = ord;
        c.postorder = 1;
        t = now();
        cholmod_factor *L = perm ? cholmod_l_analyze_p(A, perm, NULL, 0, &c) : cholmod_l_analyze(A, &c);
        double t_an = now() - t;
        free(perm);
        if (!L || c.status < CHOLMOD_OK) {
            printf("{\"ordering\":\"%s\",\"error\":\"analyze failed\",\"status\":%d,\"not_installed\":%s}\n",
                   name, c.status, c.status == CHOLMOD_NOT_INSTALLED ? "true" : "false");
            fflush(stdout);
            if (L) cholmod_l_free_factor(&L, &c);
            continue;
        }
        double lnz = c.lnz, fl = c.fl, anz = c.anz;
        int is_super = L->is_super;
        long nsuper = (long) L->nsuper;
        double t_fact = INFINITY, cpu_fact = INFINITY;
        printf("{\"ordering\":\"%s\",\"analyze_s\":%.6f,\"factorize_s_all\":[", name, t_an);
        int status = CHOLMOD_OK;
        for (int r = 0; r < reps; r++) {
            t = now();
            double c0 = cpu_now();
            cholmod_l_factorize(A, L, &c);
            double dt = now() - t, dc = cpu_now() - c0;
            if (dt < t_fact) t_fact = dt;
            if (dc < cpu_fact) cpu_fact = dc;
            if (c.status != CHOLMOD_OK) status = c.status;
            printf("%s%.6f", r ? "," : "", dt);
        }
        double stored = 0;
        if (L->is_super) stored = (double) L->xsize;
        else for (size_t j = 0; j < n; j++) stored += (double) ((SuiteSparse_long *) L->nz)[j];
        double err = NAN;
        cholmod_dense *x = status == CHOLMOD_OK ? cholmod_l_solve(CHOLMOD_A, L, b, &c) : NULL;
        if (x) {
            err = 0;
            for (size_t i = 0; i < n; i++) err = fmax(err, fabs(((double *) x->x)[i] - 1.0));
            cholmod_l_free_dense(&x, &c);
        }
        printf("],\"factorize_s\":%.6f,\"factorize_cpu_s\":%.6f,\"reps\":%d,\"status\":%d,\"posdef\":%s,\"is_super\":%s,"
               "\"nsuper\":%ld,\"is_ll\":%s,\"factor_nnz_exact\":%.0f,\"factor_nnz_stored\":%.0f,"
               "\"flops\":%.6g,\"anz\":%.0f,\"solve_max_err\":%.3g,\"n\":%zu}\n",
               t_fact, cpu_fact, reps, status, (long) L->minor == (long) n ? "true" : "false",
               is_super ? "true" : "false", nsuper, L->is_ll ? "true" : "false", lnz, stored,
               fl, anz, err, n);
        fflush(stdout);
        cholmod_l_free_factor(&L, &c);
    }
    free(list);
    cholmod_l_free_dense(&ones, &c);
    cholmod_l_free_dense(&b, &c);
    cholmod_l_free_sparse(&A, &c);
    cholmod_l_finish(&c);
    return 0;
}
