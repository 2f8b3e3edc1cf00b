/*
 * io_inp_write.c -- write a model as an Abaqus/CalculiX .inp file that io_inp.c reads back
 * into an equal model (round trip), and that CalculiX runs when it contains only solids.
 *
 * Layout: *NODE; *ELEMENT blocks in the model's element order, ELSET=<part name> (a new
 * block whenever the type or the part changes); sets; materials; one section keyword per
 * group of elements sharing the same properties (on ELSET=<part> when the group is exactly
 * one part, else on a helper *ELSET named "_bl_s<k>", which the reader does not keep as a
 * set); *BOUNDARY; a *STEP with *STATIC, *CLOAD and *DLOAD GRAV when there are loads.
 * Beam sections are written as SECTION=GENERAL (A, Iyy, 0, Izz, J; local 1 = local y) with
 * the ballast extension NAME= and a *TRANSVERSE SHEAR STIFFNESS (k G A), so that every
 * property survives.  Numbers are written in the shortest form that reads back exactly
 * (at most 20 characters, CalculiX's field width; see N()).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic.h"
#include "io.h"

/* Section groups: elements sharing a section keyword. */
enum { G_SOLID, G_BEAM, G_SPRING1, G_SPRING2, G_SPRINGA, G_DASHPOT, G_MASS };

typedef struct wgroup {
    int kind, mat, sec, dof, part, count;   /* part: the single part, -2 mixed */
    double value;
} wgroup;

typedef struct wr {
    const bl_model *m;
    bl_ctx *ctx;
    FILE *f;
    wgroup *g;
    int ng, cap;
    int *gof;                                /* group of each element */
    char num[8][32];                         /* ring of formatted numbers (N) */
    int inum;
} wr;

/* printf v with `prec` significant digits, %g (form 0) or %e (form 1), exponent compacted
 * ("e+05" -> "e5", "e-05" -> "e-5"). */
static void fmt_num(char *b, double v, int prec, int form)
{
    /* a %g of up to 17 digits needs < 32 characters; the large buffer only satisfies the
     * compiler's worst case (prec is not known to it) */
    char t[400];
    if (prec < 1) prec = 1;
    if (prec > 17) prec = 17;
    if (form) snprintf(t, sizeof t, "%.*e", prec - 1, v);
    else snprintf(t, sizeof t, "%.*g", prec, v);
    snprintf(b, 32, "%.31s", t);
    char *e = strchr(b, 'e');
    if (!e) return;
    char *d = e + 1, *q;
    if (*d == '+') memmove(d, d + 1, strlen(d));
    if (*d == '-') d++;
    for (q = d; *q == '0' && q[1]; q++) {
    }
    memmove(d, q, strlen(q) + 1);
}

/* v in the shortest form that reads back exactly and fits 20 characters (the field width
 * of CalculiX's reader); a value with no exact 20-character form (17 digits plus sign and
 * exponent) gets the most digits that fit (>= 15 significant, relative error < 1e-15). */
static const char *N(wr *w, double v)
{
    char *b = w->num[w->inum++ & 7];
    for (int prec = 15; prec <= 17; prec++)
        for (int form = 0; form < 2; form++) {
            fmt_num(b, v, prec, form);
            if (strlen(b) <= 20 && strtod(b, NULL) == v) return b;
        }
    for (int prec = 17; prec > 1; prec--)
        for (int form = 0; form < 2; form++) {
            fmt_num(b, v, prec, form);
            if (strlen(b) <= 20) return b;
        }
    return b;
}

static const char *elem_type(const bl_element *e)
{
    switch (e->type) {
    case BL_EL_HEX8: return e->variant == BL_HEX_INCOMPATIBLE ? "C3D8I" : "C3D8";
    case BL_EL_BEAM2: return "B31";
    case BL_EL_MASS: return "MASS";
    default:
        if (e->nn == 1) return "SPRING1";
        if (e->dir != BL_DIR_AXIAL) return "SPRING2";
        return e->k == 0 ? "DASHPOTA" : "SPRINGA";
    }
}

static int check_name(bl_ctx *ctx, const char *what, const char *name)
{
    size_t n = strlen(name);
    if (!n || strpbrk(name, ",=*\"\n\r") || name[0] == ' ' || name[n - 1] == ' ')
        return bl_ctx_error(ctx, BL_EINVAL, "inp export: %s name '%s' cannot be written (empty, "
                            "or contains , = * \" or surrounding blanks)", what, name);
    return BL_OK;
}

/* Key of an element's section group. */
static int group_key(wr *w, const bl_element *e, wgroup *k)
{
    memset(k, 0, sizeof *k);
    k->mat = e->mat;
    k->sec = -1;
    k->part = e->part;
    switch (e->type) {
    case BL_EL_HEX8:
        if (e->variant != BL_HEX_FULL && e->variant != BL_HEX_INCOMPATIBLE)
            return bl_ctx_error(w->ctx, BL_EUNSUP, "inp export: element %d: hex variant %d has "
                                "no Abaqus element type", e->id, e->variant);
        k->kind = G_SOLID;
        return BL_OK;
    case BL_EL_BEAM2:
        k->kind = G_BEAM;
        k->sec = e->sec;
        return BL_OK;
    case BL_EL_MASS:
        k->kind = G_MASS;
        k->value = e->m;
        return BL_OK;
    default:
        if (e->k != 0 && e->c != 0)
            return bl_ctx_error(w->ctx, BL_EUNSUP, "inp export: spring %d has both stiffness "
                                "and damping (k = %g, c = %g); .inp has separate spring and "
                                "dashpot elements", e->id, e->k, e->c);
        if (e->k == 0 && e->dir != BL_DIR_AXIAL)
            return bl_ctx_error(w->ctx, BL_EUNSUP, "inp export: damper %d acts in a global "
                                "direction; only axial dashpots (DASHPOTA) are written", e->id);
        k->kind = e->nn == 1 ? G_SPRING1 : e->dir != BL_DIR_AXIAL ? G_SPRING2 :
                  e->k == 0 ? G_DASHPOT : G_SPRINGA;
        k->dof = e->dir + 1;
        k->value = e->k != 0 ? e->k : e->c;
        k->mat = -1;
        return BL_OK;
    }
}

static int same_key(const wgroup *a, const wgroup *b)
{
    return a->kind == b->kind && a->mat == b->mat && a->sec == b->sec && a->dof == b->dof &&
           a->value == b->value;
}

static int make_groups(wr *w)
{
    const bl_model *m = w->m;
    w->gof = bl_malloc(w->ctx, (size_t)(m->nel ? m->nel : 1) * sizeof(int));
    if (!w->gof) return BL_ENOMEM;
    int last = -1;
    for (int i = 0; i < m->nel; i++) {
        wgroup k;
        int st = group_key(w, &m->el[i], &k), gi = -1;
        if (st) return st;
        if (last >= 0 && same_key(&w->g[last], &k)) gi = last;
        for (int j = 0; gi < 0 && j < w->ng; j++)
            if (same_key(&w->g[j], &k)) gi = j;
        if (gi < 0) {
            if ((st = bl_grow(w->ctx, (void **)&w->g, &w->cap, w->ng + 1, sizeof(wgroup),
                              "element groups")))
                return st;
            gi = w->ng++;
            w->g[gi] = k;
        }
        if (w->g[gi].part != m->el[i].part) w->g[gi].part = -2;
        w->g[gi].count++;
        w->gof[i] = last = gi;
    }
    /* a group names its part only if it covers the whole part */
    for (int j = 0; j < w->ng; j++) {
        if (w->g[j].part < 0) continue;
        int n = 0;
        for (int i = 0; i < m->nel; i++) n += m->el[i].part == w->g[j].part;
        if (n != w->g[j].count) w->g[j].part = -2;
    }
    return BL_OK;
}

/* A list of user ids, 16 per line. */
static void id_lines(FILE *f, const int *ids, int n)
{
    for (int i = 0; i < n; i++) fprintf(f, "%d%s", ids[i], (i + 1) % 16 && i + 1 < n ? ", " : "\n");
}

static void write_nodes_elements(wr *w)
{
    const bl_model *m = w->m;
    FILE *f = w->f;
    fprintf(f, "*NODE\n");
    for (int i = 0; i < m->nnodes; i++)
        fprintf(f, "%d, %s, %s, %s\n", m->node_id[i], N(w, m->x[3 * i]), N(w, m->x[3 * i + 1]),
                N(w, m->x[3 * i + 2]));
    const char *cur = NULL;
    int cur_part = -1;
    for (int i = 0; i < m->nel; i++) {
        const bl_element *e = &m->el[i];
        const char *t = elem_type(e);
        if (!cur || strcmp(cur, t) || cur_part != e->part) {
            fprintf(f, "*ELEMENT, TYPE=%s, ELSET=%s\n", t, m->part[e->part].name);
            cur = t;
            cur_part = e->part;
        }
        fprintf(f, "%d", e->id);
        for (int j = 0; j < e->nn; j++) fprintf(f, ", %d", m->node_id[e->n[j]]);
        fputc('\n', f);
    }
}

static int write_sets(wr *w)
{
    const bl_model *m = w->m;
    int *ids = bl_malloc(w->ctx, (size_t)(m->nel > m->nnodes ? m->nel : m->nnodes) * sizeof(int) + 1);
    if (!ids) return BL_ENOMEM;
    for (int j = 0; j < w->ng; j++) {
        if (w->g[j].part >= 0) continue;
        int n = 0;
        for (int i = 0; i < m->nel; i++)
            if (w->gof[i] == j) ids[n++] = m->el[i].id;
        fprintf(w->f, "*ELSET, ELSET=_bl_s%d\n", j + 1);
        id_lines(w->f, ids, n);
    }
    for (int s = 0; s < m->nset; s++) {
        const bl_set *set = &m->set[s];
        int st = check_name(w->ctx, "set", set->name);
        if (st) {
            bl_free(w->ctx, ids);
            return st;
        }
        fprintf(w->f, "*%s, %s=%s\n", set->is_element ? "ELSET" : "NSET",
                set->is_element ? "ELSET" : "NSET", set->name);
        for (int i = 0; i < set->n; i++)
            ids[i] = set->is_element ? m->el[set->items[i]].id : m->node_id[set->items[i]];
        id_lines(w->f, ids, set->n);
    }
    bl_free(w->ctx, ids);
    return BL_OK;
}

static void write_materials(wr *w)
{
    for (int i = 0; i < w->m->nmat; i++) {
        const bl_material *mt = &w->m->mat[i];
        fprintf(w->f, "*MATERIAL, NAME=%s\n*ELASTIC\n%s, %s\n*DENSITY\n%s\n", mt->name,
                N(w, mt->E), N(w, mt->nu), N(w, mt->rho));
        if (mt->alpha != 0 || mt->beta != 0)
            fprintf(w->f, "*DAMPING, ALPHA=%s, BETA=%s\n", N(w, mt->alpha), N(w, mt->beta));
    }
}

static void beam_section(wr *w, const char *elset, int mat, int sec)
{
    const bl_section *s = &w->m->sec[sec];
    const bl_material *mt = &w->m->mat[mat];
    double G = mt->E / (2 * (1 + mt->nu));
    fprintf(w->f, "*BEAM SECTION, ELSET=%s, MATERIAL=%s, SECTION=GENERAL, NAME=%s\n", elset,
            mt->name, s->name);
    fprintf(w->f, "%s, %s, 0, %s, %s\n", N(w, s->A), N(w, s->Iyy), N(w, s->Izz), N(w, s->J));
    if (s->orient[0] != 0 || s->orient[1] != 0 || s->orient[2] != 0)
        fprintf(w->f, "%s, %s, %s\n", N(w, s->orient[0]), N(w, s->orient[1]), N(w, s->orient[2]));
    fprintf(w->f, "*TRANSVERSE SHEAR STIFFNESS\n%s, %s\n", N(w, s->ky * G * s->A),
            N(w, s->kz * G * s->A));
}

static void write_sections(wr *w)
{
    const bl_model *m = w->m;
    char elset[BL_NAME_MAX + 16];
    /* beams first, in the model's section order (the reader creates sections in file
     * order); unused sections on empty helper sets */
    for (int s = 0; s < m->nsec; s++) {
        int used = 0;
        for (int j = 0; j < w->ng; j++) {
            if (w->g[j].kind != G_BEAM || w->g[j].sec != s) continue;
            if (w->g[j].part >= 0) snprintf(elset, sizeof elset, "%s", m->part[w->g[j].part].name);
            else snprintf(elset, sizeof elset, "_bl_s%d", j + 1);
            beam_section(w, elset, w->g[j].mat, s);
            used = 1;
        }
        if (!used && m->nmat > 0) {
            fprintf(w->f, "*ELSET, ELSET=_bl_u%d\n", s + 1);
            snprintf(elset, sizeof elset, "_bl_u%d", s + 1);
            beam_section(w, elset, 0, s);
        }
    }
    for (int j = 0; j < w->ng; j++) {
        const wgroup *g = &w->g[j];
        if (g->part >= 0) snprintf(elset, sizeof elset, "%s", m->part[g->part].name);
        else snprintf(elset, sizeof elset, "_bl_s%d", j + 1);
        switch (g->kind) {
        case G_SOLID:
            fprintf(w->f, "*SOLID SECTION, ELSET=%s, MATERIAL=%s\n", elset, m->mat[g->mat].name);
            break;
        case G_BEAM: break;
        case G_SPRING1: fprintf(w->f, "*SPRING, ELSET=%s\n%d\n%s\n", elset, g->dof, N(w, g->value)); break;
        case G_SPRING2:
            fprintf(w->f, "*SPRING, ELSET=%s\n%d, %d\n%s\n", elset, g->dof, g->dof, N(w, g->value));
            break;
        case G_SPRINGA: fprintf(w->f, "*SPRING, ELSET=%s\n%s\n", elset, N(w, g->value)); break;
        case G_DASHPOT: fprintf(w->f, "*DASHPOT, ELSET=%s\n%s\n", elset, N(w, g->value)); break;
        default: fprintf(w->f, "*MASS, ELSET=%s\n%s\n", elset, N(w, g->value)); break;
        }
    }
}

static void write_bcs_loads(wr *w)
{
    const bl_model *m = w->m;
    int any = 0, loads = 0;
    for (int i = 0; i < m->nnodes; i++) {
        for (int d = 0; d < 6; d++) {
            if (m->fixed[i] & (1u << d)) {
                if (!any++) fprintf(w->f, "*BOUNDARY\n");
                fprintf(w->f, "%d, %d, %d, %s\n", m->node_id[i], d + 1, d + 1,
                        N(w, m->fixval[6 * i + d]));
            }
            loads += m->load[6 * i + d] != 0;
        }
    }
    double g = sqrt(m->gravity[0] * m->gravity[0] + m->gravity[1] * m->gravity[1] +
                    m->gravity[2] * m->gravity[2]);
    if (!loads && g == 0) return;
    fprintf(w->f, "*STEP\n*STATIC\n");
    if (loads) {
        fprintf(w->f, "*CLOAD\n");
        for (int i = 0; i < m->nnodes; i++)
            for (int d = 0; d < 6; d++)
                if (m->load[6 * i + d] != 0)
                    fprintf(w->f, "%d, %d, %s\n", m->node_id[i], d + 1, N(w, m->load[6 * i + d]));
    }
    if (g != 0 && m->npart > 0 && m->nel > 0) {
        fprintf(w->f, "*DLOAD\n");
        for (int p = 0; p < m->npart; p++)
            fprintf(w->f, "%s, GRAV, %s, %s, %s, %s\n", m->part[p].name, N(w, g),
                    N(w, m->gravity[0] / g), N(w, m->gravity[1] / g), N(w, m->gravity[2] / g));
    }
    fprintf(w->f, "*END STEP\n");
}

static int check_names(const bl_model *m)
{
    int st = BL_OK;
    for (int i = 0; i < m->npart && !st; i++) st = check_name(m->ctx, "part", m->part[i].name);
    for (int i = 0; i < m->nmat && !st; i++) st = check_name(m->ctx, "material", m->mat[i].name);
    for (int i = 0; i < m->nsec && !st; i++) st = check_name(m->ctx, "section", m->sec[i].name);
    return st;
}

int bl_io_write_inp(const bl_model *m, const char *path)
{
    wr w;
    memset(&w, 0, sizeof w);
    w.m = m;
    w.ctx = m->ctx;
    int st = check_names(m);
    if (!st) st = make_groups(&w);
    bl_out *o = st ? NULL : bl_out_open(m->ctx, path);
    if (!st && !o) st = m->ctx->status < 0 ? m->ctx->status : BL_EIO;   /* BL_ENOMEM stays */
    if (o) {
        w.f = bl_out_file(o);
        fprintf(w.f, "** %s: written by ballast (%d nodes, %d elements)\n*HEADING\nballast model\n",
                path, m->nnodes, m->nel);
        write_nodes_elements(&w);
        st = write_sets(&w);
        if (!st) {
            write_materials(&w);
            write_sections(&w);
            write_bcs_loads(&w);
        }
        int cst = bl_out_close(o, st == BL_OK);
        if (!st) st = cst;
    }
    bl_free(m->ctx, w.g);
    bl_free(m->ctx, w.gof);
    return st;
}
