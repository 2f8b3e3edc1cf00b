/*
 * sim_load.c -- kinematics and forces of a moving load on the modal track (sim.h): the
 * contact point on a path of track nodes, interpolated with the beam's shape functions, and
 * the forces of the constant force, the unsprung mass on its contact spring and the sprung
 * oscillator, with their energy rates (docs/theory/sim.md §2-§4).
 *
 * Interpolation on a segment a -> b of length L, unit tangent t, xi = (s - s_a)/L in [0, 1]:
 *   u(xi) = t t^T [(1-xi) u_a + xi u_b] + (I - t t^T) [H1 u_a + H3 u_b]
 *           + H2 (theta_a x t) + H4 (theta_b x t)
 * with the cubic Hermite functions H1 = 1 - 3xi^2 + 2xi^3, H2 = L (xi - 2xi^2 + xi^3),
 * H3 = 3xi^2 - 2xi^3, H4 = L (xi^3 - xi^2) (Przemieniecki, Theory of Matrix Structural
 * Analysis, 1968, §5.3; Cook et al., Concepts and Applications of FEA, 4th ed., eq. 2.3-6):
 * the transverse slope of a beam is du/ds = theta x t.  The nodal forces of a point force F,
 * f_a = C_a^T F, are the consistent (work-equivalent) loads of the same shape functions.  A
 * segment with a node without rotations (a solid node) falls back to linear interpolation.
 */
#include <math.h>
#include <string.h>

#include "sim_internal.h"

/* C (3 x 6, row-major) of one node: translation block tt^T a + (I - tt^T) h, rotation block
 * -hr [t]x (theta x t = -[t]x theta) */
static void node_coef(const double t[3], double a, double h, double hr, double C[18])
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double tt = t[r] * t[c];
            C[6 * r + c] = tt * a + ((r == c) - tt) * h;
        }
    double T[9] = { 0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0 };
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) C[6 * r + 3 + c] = -hr * T[3 * r + c];
}

int sim_load_where(const sim_load *L, const bl_modes_rows *rows, double sp, sim_contact *c)
{
    c->on = 0;
    if (!(sp >= 0) || sp > L->len) return 0;
    int j = 0;
    while (j < L->npath - 2 && sp > L->scum[j + 1]) j++;
    int a = L->path[j], b = L->path[j + 1];
    const double *xa = rows->x + 3 * a, *xb = rows->x + 3 * b;
    double t[3], len = L->scum[j + 1] - L->scum[j];
    for (int d = 0; d < 3; d++) t[d] = (xb[d] - xa[d]) / len;
    double xi = (sp - L->scum[j]) / len;
    int herm = rows->ndof[a] == 6 && rows->ndof[b] == 6;
    double x2 = xi * xi, x3 = x2 * xi;
    double H1 = 1 - 3 * x2 + 2 * x3, H2 = len * (xi - 2 * x2 + x3), H3 = 3 * x2 - 2 * x3,
           H4 = len * (x3 - x2);
    /* d/ds = (1/L) d/dxi */
    double D1 = (-6 * xi + 6 * x2) / len, D2 = 1 - 4 * xi + 3 * x2, D3 = (6 * xi - 6 * x2) / len,
           D4 = 3 * x2 - 2 * xi;
    if (!herm) {
        H1 = 1 - xi, H3 = xi, H2 = H4 = 0;
        D1 = -1 / len, D3 = 1 / len, D2 = D4 = 0;
    }
    node_coef(t, 1 - xi, H1, H2, c->Ca);
    node_coef(t, xi, H3, H4, c->Cb);
    node_coef(t, -1 / len, D1, D2, c->dCa);
    node_coef(t, 1 / len, D3, D4, c->dCb);
    c->a = a, c->b = b, c->on = 1;
    for (int d = 0; d < 3; d++) c->x[d] = xa[d] + (sp - L->scum[j]) * t[d];
    return 1;
}

/* U = Phi_node v (6 values) */
static void node_vec(const bl_modes_rows *rows, int slot, const double *v, double U[6])
{
    int n = rows->ncols;
    const double *p = rows->phi + 6 * (size_t)slot * n;
    for (int d = 0; d < 6; d++) {
        double s = 0;
        for (int k = 0; k < n; k++) s += p[(size_t)d * n + k] * v[k];
        U[d] = s;
    }
}

static void apply_coef(const double C[18], const double U[6], double u[3], int add)
{
    for (int r = 0; r < 3; r++) {
        double s = add ? u[r] : 0;
        for (int d = 0; d < 6; d++) s += C[6 * r + d] * U[d];
        u[r] = s;
    }
}

void sim_contact_field(const bl_modes_rows *rows, const sim_contact *c, const double *q,
                       const double *qd, double u[3], double ud[3], double up[3])
{
    u[0] = u[1] = u[2] = ud[0] = ud[1] = ud[2] = up[0] = up[1] = up[2] = 0;
    if (!c->on) return;
    double Ua[6], Ub[6];
    node_vec(rows, c->a, q, Ua), node_vec(rows, c->b, q, Ub);
    apply_coef(c->Ca, Ua, u, 0), apply_coef(c->Cb, Ub, u, 1);
    apply_coef(c->dCa, Ua, up, 0), apply_coef(c->dCb, Ub, up, 1);
    if (qd) {
        node_vec(rows, c->a, qd, Ua), node_vec(rows, c->b, qd, Ub);
        apply_coef(c->Ca, Ua, ud, 0), apply_coef(c->Cb, Ub, ud, 1);
    }
}

void sim_contact_force(const bl_modes_rows *rows, const sim_contact *c, const double F[3],
                       double *Q)
{
    if (!c->on) return;
    int n = rows->ncols;
    for (int side = 0; side < 2; side++) {
        const double *C = side ? c->Cb : c->Ca;
        const double *p = rows->phi + 6 * (size_t)(side ? c->b : c->a) * n;
        for (int d = 0; d < 6; d++) {
            double g = C[d] * F[0] + C[6 + d] * F[1] + C[12 + d] * F[2];
            if (g == 0) continue;
            for (int k = 0; k < n; k++) Q[k] += g * p[(size_t)d * n + k];
        }
    }
}

/* Forces and energy rates of load L at the state (t, q, qd) with its bodies at (zu, zud) and
 * (zs, zsd).  Vertical springs (z); the constant force is a 3-vector.  See sim.md §3-§4. */
void sim_load_eval(const bl_sim *s, const sim_load *L, double t, const double *q,
                   const double *qd, const double zb[4], sim_eval *e)
{
    const bl_sim_load *p = &L->p;
    memset(e, 0, sizeof *e);
    e->sp = p->x0 + p->speed * t;
    sim_load_where(L, s->rows, e->sp, &e->c);
    sim_contact_field(s->rows, &e->c, q, qd, e->u, e->ud, e->up);
    double v = p->speed;
    double w = e->u[2], wd = e->ud[2] + v * e->up[2];   /* total rate of the rail point */
    double fspr = 0;                                    /* spring force on the rail (z, up) */
    double zu = zb[0], zud = zb[1], zs = zb[2], zsd = zb[3];
    double base = w, based = wd;
    if (L->bu) {
        double fc = L->kc * (w - zu);                   /* pushes the mass up, the rail down */
        e->fu += fc - p->mass * p->g;
        fspr -= fc;
        e->estore += 0.5 * L->kc * (w - zu) * (w - zu);
        e->kin += 0.5 * p->mass * zud * zud;
        e->pwork -= p->mass * p->g * zud;
        base = zu, based = zud;
    }
    if (L->bs) {
        double ex = zs - base, exd = zsd - based;
        double fs = -p->osc_k * ex - p->osc_c * exd;   /* on the sprung mass */
        e->fs = fs - p->osc_m * p->g;
        if (L->bu) e->fu -= fs;
        else fspr -= fs;
        e->estore += 0.5 * p->osc_k * ex * ex;
        e->kin += 0.5 * p->osc_m * zsd * zsd;
        e->pdiss += p->osc_c * exd * exd;
        e->pwork -= p->osc_m * p->g * zsd;
    }
    for (int d = 0; d < 3; d++) e->frail[d] = p->force[d];
    e->frail[2] += fspr;
    if (!e->c.on) return;                               /* off the path: rigid ground */
    /* constant force: power at the material velocity; spring contact sliding along the
     * deflected rail: the propulsion does -f v w' (sim.md eq. 4.3) */
    for (int d = 0; d < 3; d++) e->pwork += p->force[d] * e->ud[d];
    e->pwork -= fspr * v * e->up[2];
}

/* largest vertical-row norm^2 sum_k phi_z,k^2 over the path nodes (inverse of the track's
 * smallest modal mass at a path node, used for the coupling frequencies) */
double sim_load_flex(const bl_sim *s, const sim_load *L)
{
    double mx = 0;
    int n = s->rows->ncols;
    for (int i = 0; i < L->npath; i++) {
        const double *p = s->rows->phi + (6 * (size_t)L->path[i] + 2) * n;
        double a = 0;
        for (int k = 0; k < n; k++) a += p[k] * p[k];
        if (a > mx) mx = a;
    }
    return mx;
}
