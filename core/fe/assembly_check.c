/*
 * assembly_check.c -- numerical faults in the assembly (assembly.h): a non-finite (NaN or
 * infinite) entry of an element matrix or of a load is reported with where it comes from
 * (element id, type, part, and the material, section, spring, mass or node coordinate value
 * that is not finite) instead of propagating into K, M, C, f and surfacing later as a
 * failed factorization or NaN modes.  The checks are sums of the entries (a NaN or an
 * infinity in any term makes the sum non-finite; overflow of finite terms too, which is an
 * error as well), a small cost beside computing the element matrices.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "element_kind.h"

int bl_assembly_finite(const double *E, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += E[i];
    return isfinite(s);
}

/* The first non-finite input of element e, as "material 'steel' E = nan", or "". */
static void culprit(const bl_model *m, const bl_element *e, char *buf, size_t n)
{
    buf[0] = '\0';
    if (e->mat >= 0 && e->mat < m->nmat) {
        const bl_material *t = &m->mat[e->mat];
        const char *nm[5] = {"E", "nu", "rho", "alpha", "beta"};
        double v[5] = {t->E, t->nu, t->rho, t->alpha, t->beta};
        for (int i = 0; i < 5; i++)
            if (!isfinite(v[i])) {
                snprintf(buf, n, "material '%s' %s = %g", t->name, nm[i], v[i]);
                return;
            }
    }
    if (e->sec >= 0 && e->sec < m->nsec) {
        const bl_section *t = &m->sec[e->sec];
        const char *nm[9] = {"A", "Iyy", "Izz", "J", "ky", "kz", "orient[1]", "orient[2]",
                             "orient[3]"};
        double v[9] = {t->A, t->Iyy, t->Izz, t->J, t->ky, t->kz, t->orient[0], t->orient[1],
                       t->orient[2]};
        for (int i = 0; i < 9; i++)
            if (!isfinite(v[i])) {
                snprintf(buf, n, "section '%s' %s = %g", t->name, nm[i], v[i]);
                return;
            }
    }
    if (e->type == BL_EL_SPRING && (!isfinite(e->k) || !isfinite(e->c))) {
        snprintf(buf, n, "the spring's k = %g or c = %g", e->k, e->c);
        return;
    }
    if (e->type == BL_EL_MASS && !isfinite(e->m)) {
        snprintf(buf, n, "the point mass m = %g", e->m);
        return;
    }
    for (int j = 0; j < e->nn; j++) {
        const double *x = m->x + 3 * e->n[j];
        if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2])) {
            snprintf(buf, n, "node %d at (%g, %g, %g)", m->node_id[e->n[j]], x[0], x[1], x[2]);
            return;
        }
    }
}

int bl_assembly_nonfinite_element(const bl_assembly *a, int el, const char *what)
{
    const bl_model *m = a->model;
    const bl_element *e = &m->el[el];
    char why[256];
    culprit(m, e, why, sizeof why);
    const char *part = e->part >= 0 && e->part < m->npart ? m->part[e->part].name : "?";
    if (why[0])
        return bl_ctx_error(a->ctx, BL_EINVAL, "assembly: element %d (%s, part '%s') has a "
                            "non-finite %s matrix: %s is not finite", e->id,
                            bl_model_type_name(e->type), part, what, why);
    return bl_ctx_error(a->ctx, BL_EINVAL, "assembly: element %d (%s, part '%s') has a "
                        "non-finite %s matrix although its inputs are finite (values too large "
                        "for double precision, or a degenerate shape)", e->id,
                        bl_model_type_name(e->type), part, what);
}

int bl_assembly_check_loads(const bl_assembly *a)
{
    const bl_model *m = a->model;
    for (int k = 0; k < 3; k++)
        if (!isfinite(m->gravity[k]))
            return bl_ctx_error(a->ctx, BL_EINVAL, "assembly: gravity component %d = %g is not "
                                "finite", k + 1, m->gravity[k]);
    for (int i = 0; i < m->nnodes; i++)
        for (int k = 0; k < 6; k++)
            if (!isfinite(m->load[6 * i + k]))
                return bl_ctx_error(a->ctx, BL_EINVAL, "assembly: load %s = %g on node %d at "
                                    "(%g, %g, %g) is not finite", bl_model_dof_name(k),
                                    m->load[6 * i + k], m->node_id[i], m->x[3 * i],
                                    m->x[3 * i + 1], m->x[3 * i + 2]);
    const bl_dofmap *d = a->dof;
    for (int c = 0; c < d->nc; c++)
        if (!isfinite(d->c_val[c]))
            return bl_ctx_error(a->ctx, BL_EINVAL, "assembly: prescribed %s = %g on node %d is "
                                "not finite", bl_model_dof_name(d->c_dof[c]), d->c_val[c],
                                m->node_id[d->c_node[c]]);
    return BL_OK;
}
