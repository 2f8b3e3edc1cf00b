/*
 * test_sim_mass.c -- moving mass and moving oscillator on a simply supported beam: the modal
 * path of core/sim (modal rows, exact modal propagator + ABM for the vehicle, static start)
 * against an independent direct time integration of the full FE equations written here:
 * Newmark's average-acceleration scheme (Newmark 1959; Chopra, Dynamics of Structures, §5.4)
 * on the assembled K and M (dense, planar beam) extended by the vehicle DOF, with the
 * time-varying coupling matrices of the contact point w_c = N(s)^T u, N from the beam's cubic
 * Hermite functions (w = H1 w_a - H2 ry_a + H3 w_b - H4 ry_b for a beam along x):
 *   moving mass m on a contact spring kc:  K += kc [N N^T, -N; -N^T, 1]
 *   oscillator m, k, c on the rail point:   K += k [N N^T, -N; -N^T, 1] + c v [N N'^T, 0; -N'^T, 0]
 *                                           C += c [N N^T, -N; -N^T, 1]
 * (the c v N' terms: the damper sees the total rate of the moving point, w' = dw/ds).
 *   both (oscillator on an unsprung mass on its contact spring): the two-DOF vehicle
 * Checks: mid-span deflection and vehicle displacement histories within 2 % of their peak;
 * the moving mass on its stiff contact spring against the classical RIGID-contact moving mass
 * (M + m N N^T, 2 m v N N'^T, m v^2 N N''^T; Fryba 1972 ch. 6), also by Newmark, within 2 %;
 * a vehicle standing at mid-span (speed 0) starts in static equilibrium: deflection = the
 * Euler-Bernoulli P L^3 / (48 EI) (0.5 %, modal truncation) and no drift (1e-6); the energy
 * balance closes (1e-3 of the work).  Ctrl-C (the context's interrupt flag) stops a run
 * with BL_EINTR after the current step and keeps the history, the stopping state included.
 */
#include <lapacke.h>

#include "test_sim_beam.h"

typedef struct veh {
    int kind;                /* 0 mass on contact spring, 1 oscillator on the rail, 2 oscillator
                                on an unsprung mass mu on the contact spring kc */
    double m, k, c, v, g;
    double mu, kc;           /* kind 2 */
} veh;

/* N and N' (d/ds) at distance s along the beam (planar DOF: uz, ry) */
static void shape_vec(const sbeam *b, const bl_dofmap *d, double s, double *N, double *Np)
{
    memset(N, 0, (size_t)d->neq * sizeof(double));
    memset(Np, 0, (size_t)d->neq * sizeof(double));
    if (s < 0 || s > b->L) return;
    int nel = b->nn - 1;
    double le = b->L / nel;
    int e = (int)(s / le);
    if (e >= nel) e = nel - 1;
    double xi = (s - e * le) / le, x2 = xi * xi, x3 = x2 * xi;
    double H[4] = { 1 - 3 * x2 + 2 * x3, le * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, le * (x3 - x2) };
    double D[4] = { (-6 * xi + 6 * x2) / le, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / le, 3 * x2 - 2 * xi };
    int na = b->nodes[e], nb = b->nodes[e + 1];
    int eq[4] = { d->eq[6 * na + 2], d->eq[6 * na + 4], d->eq[6 * nb + 2], d->eq[6 * nb + 4] };
    double sg[4] = { 1, -1, 1, -1 };
    for (int i = 0; i < 4; i++)
        if (eq[i] >= 0) N[eq[i]] += sg[i] * H[i], Np[eq[i]] += sg[i] * D[i];
}

static void dense(const cholmod_sparse *S, double *A, int n, int ld)
{
    const int *cp = S->p, *ri = S->i;
    const double *x = S->x;
    for (int j = 0; j < n; j++)
        for (int p = cp[j]; p < cp[j + 1]; p++) A[ri[p] * ld + j] = A[j * ld + ri[p]] = x[p];
}

/* N'' (d2/ds2) at s */
static void shape_vec2(const sbeam *b, const bl_dofmap *d, double s, double *Npp)
{
    memset(Npp, 0, (size_t)d->neq * sizeof(double));
    if (s < 0 || s > b->L) return;
    int nel = b->nn - 1;
    double le = b->L / nel;
    int e = (int)(s / le);
    if (e >= nel) e = nel - 1;
    double xi = (s - e * le) / le;
    double D2[4] = { (-6 + 12 * xi) / (le * le), (-4 + 6 * xi) / le, (6 - 12 * xi) / (le * le),
                     (6 * xi - 2) / le };
    int na = b->nodes[e], nb = b->nodes[e + 1];
    int eq[4] = { d->eq[6 * na + 2], d->eq[6 * na + 4], d->eq[6 * nb + 2], d->eq[6 * nb + 4] };
    double sg[4] = { 1, -1, 1, -1 };
    for (int i = 0; i < 4; i++)
        if (eq[i] >= 0) Npp[eq[i]] += sg[i] * D2[i];
}

/* The classical moving mass with RIGID contact (the mass follows the beam point w_c = N^T u):
 *   (M + m N N^T) u'' + 2 m v N N'^T u' + (K + m v^2 N N''^T) u = -m g N
 * (the mass's acceleration d2w_c/dt2 = N^T u'' + 2 v N'^T u' + v^2 N''^T u; Fryba 1972 ch. 6,
 * Lou, Dai & Zeng, J. Sound Vib. 2005), by Newmark from rest at s = 0.  Mid-span samples. */
static void newmark_rigid(const sbeam *b, double m, double v, double g, double dt, int nsteps,
                          int every, double *out_w)
{
    const bl_dofmap *d = b->a->dof;
    int n = d->neq;
    double *K0 = calloc((size_t)n * n, sizeof(double)), *M0 = calloc((size_t)n * n, sizeof(double));
    double *A = malloc((size_t)n * n * sizeof(double)), *Mt = malloc((size_t)n * n * sizeof(double));
    double *Ct = malloc((size_t)n * n * sizeof(double)), *Kt = malloc((size_t)n * n * sizeof(double));
    double *X = calloc(n, sizeof(double)), *V = calloc(n, sizeof(double)), *Ac = calloc(n, sizeof(double));
    double *r = malloc(n * sizeof(double)), *N = malloc(n * sizeof(double)), *Np = malloc(n * sizeof(double));
    double *Npp = malloc(n * sizeof(double));
    int *piv = malloc(n * sizeof(int));
    dense(b->a->K, K0, n, n);
    dense(b->a->M, M0, n, n);
    double a0 = 4 / (dt * dt), a1 = 2 / dt, a2 = 4 / dt;
    int mid = d->eq[6 * b->nodes[b->nn / 2] + 2], k = 0;
    out_w[k++] = 0;
    for (int s = 1; s <= nsteps; s++) {
        double sp = v * s * dt;
        shape_vec(b, d, sp, N, Np);
        shape_vec2(b, d, sp, Npp);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                Mt[i * n + j] = M0[i * n + j] + m * N[i] * N[j];
                Ct[i * n + j] = 2 * m * v * N[i] * Np[j];
                Kt[i * n + j] = K0[i * n + j] + m * v * v * N[i] * Npp[j];
            }
        for (int i = 0; i < n * n; i++) A[i] = Kt[i] + a0 * Mt[i] + a1 * Ct[i];
        for (int i = 0; i < n; i++) {
            double acc = -m * g * N[i];
            for (int j = 0; j < n; j++)
                acc += Mt[i * n + j] * (a0 * X[j] + a2 * V[j] + Ac[j]) + Ct[i * n + j] * (a1 * X[j] + V[j]);
            r[i] = acc;
        }
        LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, A, n, piv, r, 1);
        for (int i = 0; i < n; i++) {
            double an = a0 * (r[i] - X[i]) - a2 * V[i] - Ac[i];
            V[i] += 0.5 * dt * (Ac[i] + an);
            Ac[i] = an, X[i] = r[i];
        }
        if (s % every == 0) out_w[k++] = X[mid];
    }
    free(K0), free(M0), free(A), free(Mt), free(Ct), free(Kt), free(X), free(V), free(Ac), free(r);
    free(N), free(Np), free(Npp), free(piv);
}


/* Newmark run from the static start at s = x0; returns samples of (mid-span uz, z) */
static void newmark(const sbeam *b, const veh *V, double x0, double dt, int nsteps, int every,
                    double *out_w, double *out_z)
{
    const bl_dofmap *d = b->a->dof;
    int n = d->neq, nt = n + 1;
    double *K0 = calloc((size_t)nt * nt, sizeof(double)), *M = calloc((size_t)nt * nt, sizeof(double));
    double *K = malloc((size_t)nt * nt * sizeof(double)), *C = malloc((size_t)nt * nt * sizeof(double));
    double *A = malloc((size_t)nt * nt * sizeof(double));
    double *X = calloc(nt, sizeof(double)), *Vv = calloc(nt, sizeof(double)), *Ac = calloc(nt, sizeof(double));
    double *r = malloc(nt * sizeof(double)), *N = malloc(n * sizeof(double)), *Np = malloc(n * sizeof(double));
    int *piv = malloc(nt * sizeof(int));
    dense(b->a->K, K0, n, nt);
    dense(b->a->M, M, n, nt);
    M[n * nt + n] = V->m;
    double kk = V->k;
    /* coupling matrices at time t */
#define BUILD(t)                                                                              \
    do {                                                                                      \
        memcpy(K, K0, (size_t)nt * nt * sizeof(double));                                      \
        memset(C, 0, (size_t)nt * nt * sizeof(double));                                       \
        shape_vec(b, d, x0 + V->v * (t), N, Np);                                              \
        for (int i = 0; i < n; i++) {                                                         \
            for (int j = 0; j < n; j++) {                                                     \
                K[i * nt + j] += kk * N[i] * N[j];                                            \
                if (V->kind == 1) {                                                           \
                    K[i * nt + j] += V->c * V->v * N[i] * Np[j];                              \
                    C[i * nt + j] += V->c * N[i] * N[j];                                      \
                }                                                                             \
            }                                                                                 \
            K[i * nt + n] -= kk * N[i], K[n * nt + i] -= kk * N[i];                           \
            if (V->kind == 1) {                                                               \
                K[n * nt + i] -= V->c * V->v * Np[i];                                         \
                C[i * nt + n] -= V->c * N[i], C[n * nt + i] -= V->c * N[i];                   \
            }                                                                                 \
        }                                                                                     \
        K[n * nt + n] += kk;                                                                  \
        if (V->kind == 1) C[n * nt + n] += V->c;                                              \
    } while (0)
    /* static start: (K) X = F */
    BUILD(0.0);
    memcpy(A, K, (size_t)nt * nt * sizeof(double));
    memset(X, 0, nt * sizeof(double));
    X[n] = -V->m * V->g;
    LAPACKE_dgesv(LAPACK_ROW_MAJOR, nt, 1, A, nt, piv, X, 1);
    double a0 = 4 / (dt * dt), a1 = 2 / dt, a2 = 4 / dt;
    int mid = d->eq[6 * b->nodes[b->nn / 2] + 2], k = 0;
    out_w[k] = X[mid], out_z[k++] = X[n];
    for (int s = 1; s <= nsteps; s++) {
        double t = s * dt;
        BUILD(t);
        for (int i = 0; i < nt * nt; i++) A[i] = K[i] + a0 * M[i] + a1 * C[i];
        for (int i = 0; i < nt; i++) {
            double acc = i == n ? -V->m * V->g : 0;
            for (int j = 0; j < nt; j++)
                acc += M[i * nt + j] * (a0 * X[j] + a2 * Vv[j] + Ac[j]) + C[i * nt + j] * (a1 * X[j] + Vv[j]);
            r[i] = acc;
        }
        LAPACKE_dgesv(LAPACK_ROW_MAJOR, nt, 1, A, nt, piv, r, 1);
        for (int i = 0; i < nt; i++) {
            double an = a0 * (r[i] - X[i]) - a2 * Vv[i] - Ac[i];
            Vv[i] += 0.5 * dt * (Ac[i] + an);
            Ac[i] = an, X[i] = r[i];
        }
        if (s % every == 0) out_w[k] = X[mid], out_z[k++] = X[n];
    }
#undef BUILD
    free(K0), free(M), free(K), free(C), free(A), free(X), free(Vv), free(Ac), free(r), free(N);
    free(Np), free(piv);
}

/* Two vehicle DOF (kind 2): unsprung mass mu on the contact spring kc at the rail point, the
 * sprung mass m on k, c above it; X = (u, z_u, z_s):
 *   K += kc [N N^T, -N, 0; -N^T, 1, 0; 0, 0, 0] + k [0; ., 1, -1; ., -1, 1],  C = c [same k pattern]
 * Newmark from the static solution at s = x0 (K X = F). */
static void newmark2(const sbeam *b, const veh *V, double x0, double dt, int nsteps, int every,
                     double *out_w, double *out_z)
{
    const bl_dofmap *d = b->a->dof;
    int n = d->neq, nt = n + 2, iu = n, is = n + 1;
    double *K0 = calloc((size_t)nt * nt, sizeof(double)), *M = calloc((size_t)nt * nt, sizeof(double));
    double *K = malloc((size_t)nt * nt * sizeof(double)), *C = calloc((size_t)nt * nt, sizeof(double));
    double *A = malloc((size_t)nt * nt * sizeof(double));
    double *X = calloc(nt, sizeof(double)), *Vv = calloc(nt, sizeof(double)), *Ac = calloc(nt, sizeof(double));
    double *r = malloc(nt * sizeof(double)), *N = malloc(n * sizeof(double)), *Np = malloc(n * sizeof(double));
    int *piv = malloc(nt * sizeof(int));
    dense(b->a->K, K0, n, nt);
    dense(b->a->M, M, n, nt);
    M[iu * nt + iu] = V->mu, M[is * nt + is] = V->m;
    K0[iu * nt + iu] += V->k, K0[is * nt + is] += V->k, K0[iu * nt + is] -= V->k, K0[is * nt + iu] -= V->k;
    C[iu * nt + iu] += V->c, C[is * nt + is] += V->c, C[iu * nt + is] -= V->c, C[is * nt + iu] -= V->c;
    double F[2] = { -V->mu * V->g, -V->m * V->g };
    for (int s = 0; s <= nsteps; s++) {
        double t = s * dt;
        memcpy(K, K0, (size_t)nt * nt * sizeof(double));
        shape_vec(b, d, x0 + V->v * t, N, Np);
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++) K[i * nt + j] += V->kc * N[i] * N[j];
            K[i * nt + iu] -= V->kc * N[i], K[iu * nt + i] -= V->kc * N[i];
        }
        K[iu * nt + iu] += V->kc;
        if (s == 0) {                              /* static start */
            memcpy(A, K, (size_t)nt * nt * sizeof(double));
            memset(X, 0, nt * sizeof(double));
            X[iu] = F[0], X[is] = F[1];
            LAPACKE_dgesv(LAPACK_ROW_MAJOR, nt, 1, A, nt, piv, X, 1);
            out_w[0] = X[d->eq[6 * b->nodes[b->nn / 2] + 2]], out_z[0] = X[is];
            continue;
        }
        double a0 = 4 / (dt * dt), a1 = 2 / dt, a2 = 4 / dt;
        for (int i = 0; i < nt * nt; i++) A[i] = K[i] + a0 * M[i] + a1 * C[i];
        for (int i = 0; i < nt; i++) {
            double acc = i == iu ? F[0] : i == is ? F[1] : 0;
            for (int j = 0; j < nt; j++)
                acc += M[i * nt + j] * (a0 * X[j] + a2 * Vv[j] + Ac[j]) + C[i * nt + j] * (a1 * X[j] + Vv[j]);
            r[i] = acc;
        }
        LAPACKE_dgesv(LAPACK_ROW_MAJOR, nt, 1, A, nt, piv, r, 1);
        for (int i = 0; i < nt; i++) {
            double an = a0 * (r[i] - X[i]) - a2 * Vv[i] - Ac[i];
            Vv[i] += 0.5 * dt * (Ac[i] + an);
            Ac[i] = an, X[i] = r[i];
        }
        if (s % every == 0) out_w[s / every] = X[d->eq[6 * b->nodes[b->nn / 2] + 2]], out_z[s / every] = X[is];
    }
    free(K0), free(M), free(K), free(C), free(A), free(X), free(Vv), free(Ac), free(r), free(N);
    free(Np), free(piv);
}

/* the same with core/sim; fills the same samples and checks the energy balance */
static void modal(sbeam *b, const veh *V, double x0, double dt, int nsteps, int every,
                  double *out_w, double *out_z, double *wstat)
{
    bl_ctx *c = b->ctx;
    bl_sim *s = NULL;
    ASSERT_EQ_INT(sbeam_sim(b, 0, &s), 0);
    if (!s) return;
    int *path = bl_malloc(c, (size_t)b->nn * sizeof(int));
    for (int i = 0; i < b->nn; i++) path[i] = i;
    bl_sim_load ld;
    memset(&ld, 0, sizeof ld);
    ld.npath = b->nn, ld.path = path, ld.speed = V->v, ld.x0 = x0, ld.g = V->g;
    if (V->kind == 0) ld.mass = V->m, ld.kc = V->k;
    else ld.osc_m = V->m, ld.osc_k = V->k, ld.osc_c = V->c;
    if (V->kind == 2) ld.mass = V->mu, ld.kc = V->kc;
    ASSERT_TRUE(bl_sim_add_load(s, &ld) >= 0);
    ASSERT_TRUE(bl_sim_add_probe(s, "mid", b->nn / 2) >= 0);
    bl_sim_opts o = { 0 };
    o.dt = dt, o.every = every * dt, o.quiet = 1;
    int st = bl_sim_init(s, &o);
    if (!st) st = bl_sim_step(s, nsteps);
    if (st) printf("%s\n", bl_ctx_message(c));
    ASSERT_EQ_INT(st, 0);
    if (st) {
        bl_free(c, path);
        bl_sim_free(&s);
        return;
    }
    const bl_hist *h = bl_sim_history(s);
    int cw = bl_hist_find(h, "probes.mid.uz"), cz = bl_hist_find(h, V->kind ? "loads.1.z_osc" : "loads.1.z_mass");
    int ek = bl_hist_find(h, "energy.kinetic"), es = bl_hist_find(h, "energy.strain"),
        ed = bl_hist_find(h, "energy.dissipated"), ew = bl_hist_find(h, "energy.work");
    ASSERT_EQ_INT(h->nrow, nsteps / every + 1);
    for (int r = 0; r < h->nrow && r <= nsteps / every; r++) out_w[r] = h->col[cw][r], out_z[r] = h->col[cz][r];
    double bmax = 0, wk = 0;
    for (int r = 0; r < h->nrow; r++) {
        double E = h->col[ek][r] + h->col[es][r] - h->col[ek][0] - h->col[es][0];
        bmax = fmax(bmax, fabs(E + h->col[ed][r] - h->col[ew][r]));
        wk = fmax(wk, fabs(h->col[ew][r]));
    }
    printf("   energy: max |dE + dissipated - work| = %.3e J of work %.4e J\n", bmax, wk);
    if (V->v > 0) ASSERT_TRUE(bmax <= 1e-3 * wk);
    *wstat = h->col[cw][0];
    bl_free(c, path);
    bl_sim_free(&s);
}

static void compare(const char *what, const double *a, const double *b, int n, double tol)
{
    double e = 0, p = 0;
    for (int i = 0; i < n; i++) e = fmax(e, fabs(a[i] - b[i])), p = fmax(p, fabs(b[i]));
    printf("   %s: peak %.6e, max |modal - Newmark| %.3e (%.3f %%)\n", what, p, e, 100 * e / p);
    ASSERT_TRUE(p > 0);
    ASSERT_TRUE(e <= tol * p);
}

static void run(sbeam *b, const char *name, const veh *V, double x0, double T, double dt)
{
    int nsteps = (int)(T / dt + 0.5), every = 20, ns = nsteps / every + 1;
    double *w1 = calloc(ns, sizeof(double)), *z1 = calloc(ns, sizeof(double));
    double *w2 = calloc(ns, sizeof(double)), *z2 = calloc(ns, sizeof(double)), wst = 0;
    printf("%s, v = %.2f m/s, x0 = %.2f m, %d steps of %.2e s\n", name, V->v, x0, nsteps, dt);
    if (V->kind == 2) newmark2(b, V, x0, dt, nsteps, every, w2, z2);
    else newmark(b, V, x0, dt, nsteps, every, w2, z2);
    modal(b, V, x0, dt, nsteps, every, w1, z1, &wst);
    if (V->v > 0) {
        compare("mid-span uz", w1, w2, ns, 0.02);
        compare("vehicle z", z1, z2, ns, 0.02);
    } else {
        double P = V->m * V->g, ex = -P * pow(b->L, 3) / (48 * b->EI), drift = 0;
        for (int i = 0; i < ns; i++) drift = fmax(drift, fabs(w1[i] - wst));
        printf("   at rest: static start %.6e m, Euler-Bernoulli %.6e m, Newmark %.6e m, drift %.2e\n",
               wst, ex, w2[0], drift);
        ASSERT_NEAR(wst, ex, 5e-3);
        ASSERT_NEAR(wst, w2[0], 5e-3);
        ASSERT_TRUE(drift <= 1e-6 * fabs(ex));
    }
    free(w1), free(z1), free(w2), free(z2);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    sbeam b;
    ASSERT_EQ_INT(sbeam_build(&b, 20.0, 0.3, 20, 30, 0, 1), 0);
    if (!b.md) return BL_TEST_END();
    double w1 = (M_PI / b.L) * (M_PI / b.L) * sqrt(b.EI / b.mu), vcr = w1 * b.L / M_PI;
    printf("beam: %d free DOF, %d modes, f1 = %.3f Hz, v_cr = %.2f m/s, mass %.0f kg\n",
           b.a->dof->neq, b.md->ncols, w1 / (2 * M_PI), vcr, b.mu * b.L);
    veh mass = { 0, 5000, 1e9, 0, 0.3 * vcr, 9.81, 0, 0 };
    run(&b, "moving mass (5000 kg on kc = 1e9 N/m)", &mass, 0, b.L / mass.v, 2e-5);
    {
        /* the contact spring against the rigid-contact moving mass (classical formulation) */
        double dt = 2e-5, T = b.L / mass.v;
        int nsteps = (int)(T / dt + 0.5), every = 20, ns = nsteps / every + 1;
        double *wr = calloc(ns, sizeof(double)), *wm = calloc(ns, sizeof(double));
        double *zm = calloc(ns, sizeof(double)), wst = 0;
        newmark_rigid(&b, mass.m, mass.v, mass.g, dt, nsteps, every, wr);
        modal(&b, &mass, 0, dt, nsteps, every, wm, zm, &wst);
        printf("moving mass, contact spring kc = 1e9 N/m vs rigid contact (Newmark):\n");
        compare("mid-span uz", wm, wr, ns, 0.02);
        free(wr), free(wm), free(zm);
    }
    double ks = 5000 * pow(2 * M_PI * 3, 2), cs = 2 * 0.1 * sqrt(ks * 5000);
    veh osc = { 1, 5000, ks, cs, 0.3 * vcr, 9.81, 0, 0 };
    run(&b, "moving oscillator (5000 kg, 3 Hz, 10 %)", &osc, 0, b.L / osc.v, 1e-4);
    veh osc2 = osc;
    osc2.v = 0.7 * vcr;
    run(&b, "moving oscillator, fast", &osc2, 0, b.L / osc2.v, 1e-4);
    veh two = osc;
    two.kind = 2, two.mu = 1000, two.kc = 1e9, two.v = 0.5 * vcr;
    run(&b, "two-DOF vehicle (1000 kg unsprung on 1e9 N/m + 5000 kg on 3 Hz)", &two, 0, b.L / two.v, 2e-5);
    veh rest = osc;
    rest.v = 0;
    run(&b, "oscillator at rest at mid-span", &rest, b.L / 2, 0.2, 1e-4);
    /* Ctrl-C: the interrupt flag stops the run, the history is kept */
    bl_sim *s = NULL;
    ASSERT_EQ_INT(sbeam_sim(&b, 0, &s), 0);
    int path[2] = { 0, b.nn - 1 };
    bl_sim_load ld;
    memset(&ld, 0, sizeof ld);
    ld.npath = 2, ld.path = path, ld.speed = 10, ld.force[2] = -1e3;
    ASSERT_TRUE(bl_sim_add_load(s, &ld) >= 0);
    bl_sim_opts o = { 0 };
    o.dt = 1e-4, o.every = 1e-2, o.quiet = 1;
    ASSERT_EQ_INT(bl_sim_init(s, &o), 0);
    ASSERT_EQ_INT(bl_sim_step(s, 3), 0);
    bl_ctx_interrupt(b.ctx);
    ASSERT_EQ_INT(bl_sim_run(s, 1.0), BL_EINTR);
    ASSERT_STR_CONTAINS(bl_ctx_message(b.ctx), "interrupted");
    const bl_hist *h = bl_sim_history(s);
    printf("interrupted at t = %g s, %d history rows, last t = %g\n", bl_sim_time(s), h->nrow,
           h->col[0][h->nrow - 1]);
    ASSERT_EQ_INT(h->nrow, 2);
    ASSERT_NEAR(h->col[0][h->nrow - 1], 4e-4, 1e-9);
    bl_sim_free(&s);
    sbeam_free(&b);
    return BL_TEST_END();
}
