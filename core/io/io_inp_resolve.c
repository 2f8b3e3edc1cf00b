/*
 * io_inp_resolve.c -- second pass of the .inp reader: materials, section assignment,
 * parts, beam sections, elements, sets, boundary conditions and loads, from the
 * description parsed by io_inp.c.  Errors name the file and line of the definition
 * concerned.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "element.h"
#include "io.h"
#include "io_inp_internal.h"

/* ---- resolution ----------------------------------------------------------------------- */

static int find_pmat(const inp *p, const char *name)
{
    for (int i = 0; i < p->nmat; i++)
        if (!strcasecmp(p->mat[i].name, name)) return i;
    return -1;
}

static int wrap_at(inp *p, int file, int line)
{
    char msg[BL_MSG_MAX];
    snprintf(msg, sizeof msg, "%s", bl_ctx_message(p->ctx));
    return bl_inp_perr_at(p, file, line, p->ctx->status < 0 ? p->ctx->status : BL_EINVAL, msg);
}

static int resolve_materials(inp *p)
{
    for (int i = 0; i < p->nmat; i++) {
        pmat *pm = &p->mat[i];
        if (!pm->has_elastic) continue;  /* an error only if a section uses it */
        pm->model_index = bl_model_add_material(p->m, &pm->mat);
        if (pm->model_index < 0) return wrap_at(p, pm->file, pm->line);
    }
    return BL_OK;
}

/* Which element kinds a section kind accepts. */
static int sec_accepts(int skind, int ekind)
{
    switch (skind) {
    case S_SOLID: return ekind == K_C3D8 || ekind == K_C3D8I;
    case S_BEAM: return ekind == K_B31;
    case S_SPRING: return ekind == K_SPRINGA || ekind == K_SPRING1 || ekind == K_SPRING2;
    case S_DASHPOT: return ekind == K_DASHPOTA;
    default: return ekind == K_MASS;
    }
}

static int assign_one(inp *p, int si, int ei)
{
    static const char *const sk[] = {"*SOLID SECTION", "*BEAM SECTION", "*SPRING", "*DASHPOT",
                                     "*MASS"};
    psec *s = &p->sec[si];
    pel *e = &p->el[ei];
    char msg[BL_MSG_MAX];
    if (!sec_accepts(s->kind, e->kind)) {
        snprintf(msg, sizeof msg, "%s, ELSET=%s: element %d is a %s, which this keyword does not "
                 "describe", sk[s->kind], s->elset, e->id, bl_inp_kind_names[e->kind]);
        return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
    }
    if (e->sec >= 0 && e->sec != si) {
        snprintf(msg, sizeof msg, "%s, ELSET=%s: element %d already has a section (%s:%d)",
                 sk[s->kind], s->elset, e->id, p->files[p->sec[e->sec].file],
                 p->sec[e->sec].line);
        return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
    }
    e->sec = si;
    return BL_OK;
}

static int assign_sections(inp *p)
{
    char msg[BL_MSG_MAX];
    for (int si = 0; si < p->nsec; si++) {
        psec *s = &p->sec[si];
        int part = bl_inp_find_part(p, s->elset), st;
        if (part >= 0) {
            for (int i = 0; i < p->nel; i++)
                if (p->el[i].part == part && (st = assign_one(p, si, i))) return st;
            continue;
        }
        int set = bl_inp_find_pset(p, s->elset, 1);
        if (set < 0) {
            snprintf(msg, sizeof msg, "section ELSET=%s: expected a part (ELSET= of *ELEMENT) "
                     "or an *ELSET of that name, found neither", s->elset);
            return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
        }
        for (int j = 0; j < p->set[set].n; j++) {
            int ei = bl_inp_imap_get(&p->elems, p->set[set].ids[j]);
            if (ei < 0) {
                snprintf(msg, sizeof msg, "*ELSET %s: element %d is not defined", s->elset,
                         p->set[set].ids[j]);
                return bl_inp_perr_at(p, p->set[set].file, p->set[set].line, BL_EINVAL, msg);
            }
            if ((st = assign_one(p, si, ei))) return st;
        }
    }
    return BL_OK;
}

/* Material index in the model for a section, or an error at the section's line. */
static int section_material(inp *p, const psec *s, int *mi)
{
    char msg[BL_MSG_MAX];
    int pm = find_pmat(p, s->mat);
    if (pm < 0) {
        snprintf(msg, sizeof msg, "section ELSET=%s: material %s is not defined (no *MATERIAL, "
                 "NAME=%s)", s->elset, s->mat, s->mat);
        return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
    }
    if (p->mat[pm].model_index < 0) {
        snprintf(msg, sizeof msg, "*MATERIAL, NAME=%s: expected an *ELASTIC definition (used "
                 "by the section at %s:%d), found none", s->mat, p->files[s->file], s->line);
        return bl_inp_perr_at(p, p->mat[pm].file, p->mat[pm].line, BL_EINVAL, msg);
    }
    *mi = p->mat[pm].model_index;
    return BL_OK;
}

/* Beam section properties from the shape (Abaqus local 1 = ballast local y, 2 = z).
 * Shear coefficients: Cowper (1966), J. Appl. Mech. 33:335, Table 1 (solid and hollow
 * circle); rectangles and I-sections from bl_section_rectangle / bl_section_ibeam; GENERAL from *TRANSVERSE SHEAR STIFFNESS
 * K = k G A, else k = 1. */
static int beam_props(inp *p, const psec *s, const bl_material *mat, bl_section *bs)
{
    const double pi = 3.14159265358979323846, nu = mat->nu, *d = s->dims;
    char msg[BL_MSG_MAX];
    memset(bs, 0, sizeof *bs);
    static const struct { const char *shape; int first, n; } pos[] = {
        {"RECT", 0, 2}, {"CIRC", 0, 1}, {"PIPE", 0, 2}, {"I", 1, 6}};
    for (int k = 0; k < 4; k++)
        for (int i = pos[k].first; !strcmp(s->shape, pos[k].shape) && i < pos[k].first + pos[k].n; i++)
            if (!(d[i] > 0)) {
                snprintf(msg, sizeof msg, "*BEAM SECTION, SECTION=%s: expected a positive "
                         "dimension %d, found %g", s->shape, i + 1, d[i]);
                return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
            }
    if (!strcmp(s->shape, "RECT")) {
        bl_section_rectangle(d[0], d[1], bs);
    } else if (!strcmp(s->shape, "I")) {
        /* Abaqus I: l (origin offset, ignored: the beam axis is the centroid), h (along 2 =
         * local z), b1 bottom / b2 top flange widths (along 1 = local y), t1 bottom / t2
         * top flange and t3 web thicknesses; the same as ANSYS SECTYPE,I */
        if (d[4] + d[5] >= d[1] || d[6] > fmin(d[2], d[3])) {
            snprintf(msg, sizeof msg, "*BEAM SECTION, SECTION=I: expected t1 + t2 < h and t3 <= "
                     "b1, b2, found h = %g, t1 = %g, t2 = %g, t3 = %g", d[1], d[4], d[5], d[6]);
            return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
        }
        bl_section_ibeam(d[2], d[3], d[1], d[4], d[5], d[6], bs);
    } else if (!strcmp(s->shape, "CIRC")) {
        bs->A = pi * d[0] * d[0];
        bs->Iyy = bs->Izz = pi * pow(d[0], 4) / 4;
        bs->J = 2 * bs->Iyy;
        bs->ky = bs->kz = 6 * (1 + nu) / (7 + 6 * nu);
    } else if (!strcmp(s->shape, "PIPE")) {
        double ro = d[0], ri = d[0] - d[1], q = ri / ro, q2 = (1 + q * q) * (1 + q * q);
        if (ri < 0) {
            snprintf(msg, sizeof msg, "*BEAM SECTION, SECTION=PIPE: expected wall thickness "
                     "<= radius, found r = %g, t = %g", d[0], d[1]);
            return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
        }
        bs->A = pi * (ro * ro - ri * ri);
        bs->Iyy = bs->Izz = pi * (pow(ro, 4) - pow(ri, 4)) / 4;
        bs->J = 2 * bs->Iyy;
        bs->ky = bs->kz = 6 * (1 + nu) * q2 / ((7 + 6 * nu) * q2 + (20 + 12 * nu) * q * q);
    } else {
        if (d[2] != 0) {
            snprintf(msg, sizeof msg, "*BEAM SECTION, SECTION=GENERAL: expected I12 = 0 "
                     "(principal axes), found %g", d[2]);
            return bl_inp_perr_at(p, s->file, s->line, BL_EUNSUP, msg);
        }
        bs->A = d[0];
        bs->Iyy = d[1];
        bs->Izz = d[3];
        bs->J = d[4];
        bs->ky = bs->kz = 1.0;
    }
    if (s->has_shear) {
        double G = mat->E / (2 * (1 + nu));
        bs->ky = s->k11 / (G * bs->A);
        bs->kz = s->k22 / (G * bs->A);
    }
    memcpy(bs->orient, s->bs.orient, sizeof bs->orient);
    snprintf(bs->name, BL_NAME_MAX, "%s", s->name);
    return BL_OK;
}

static int differ(double a, double b)
{
    return fabs(a - b) > 1e-12 * fmax(fabs(a), fabs(b));
}

/* Model section index for a beam section (created once per name). */
static int beam_section_index(inp *p, psec *s, int mi, int *out)
{
    bl_section bs, *old;
    int st = beam_props(p, s, &p->m->mat[mi], &bs);
    if (st) return st;
    int idx = bl_model_find_section(p->m, bs.name);
    if (idx >= 0) {
        old = &p->m->sec[idx];
        if (differ(old->A, bs.A) || differ(old->Iyy, bs.Iyy) || differ(old->Izz, bs.Izz) ||
            differ(old->J, bs.J) || differ(old->ky, bs.ky) || differ(old->kz, bs.kz) ||
            memcmp(old->orient, bs.orient, sizeof bs.orient))
            return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, "*BEAM SECTION: a different section "
                           "with this NAME= was defined before");
    } else if ((idx = bl_model_add_section(p->m, &bs)) < 0) {
        return wrap_at(p, s->file, s->line);
    }
    *out = idx;
    return BL_OK;
}

/* The part of an element: its *ELEMENT ELSET=, else the elset of its section. */
static int element_part(inp *p, pel *e, int *part)
{
    if (e->part >= 0) {
        *part = e->part;
        return BL_OK;
    }
    const char *name = p->sec[e->sec].elset;
    int si = bl_inp_find_pset(p, name, 1), i, st;
    if (si >= 0) name = p->set[si].name;  /* the spelling of the *ELSET */
    i = bl_inp_find_part(p, name);
    if (i < 0) {
        if ((st = bl_grow(p->ctx, (void **)&p->parts, &p->cap_parts, p->nparts + 1, BL_NAME_MAX,
                          "parts")))
            return st;
        i = p->nparts++;
        snprintf(p->parts[i], BL_NAME_MAX, "%s", name);
    }
    *part = e->part = i;
    return BL_OK;
}

static int make_parts(inp *p)
{
    char msg[BL_MSG_MAX];
    int st;
    for (int i = 0; i < p->nel; i++) {
        pel *e = &p->el[i];
        if (e->sec < 0) {
            snprintf(msg, sizeof msg, "element %d (%s) has no section: expected a %s covering "
                     "its element set, found none", e->id, bl_inp_kind_names[e->kind],
                     e->kind <= K_C3D8I ? "*SOLID SECTION" : e->kind == K_B31 ? "*BEAM SECTION" :
                     e->kind == K_MASS ? "*MASS" : e->kind == K_DASHPOTA ? "*DASHPOT" : "*SPRING");
            return bl_inp_perr_at(p, e->file, e->line, BL_EINVAL, msg);
        }
        int part;
        if ((st = element_part(p, e, &part))) return st;
    }
    for (int i = 0; i < p->nparts; i++) {
        int variant = BL_HEX_FULL;
        for (int j = 0; j < p->nel; j++)
            if (p->el[j].part == i && p->el[j].kind <= K_C3D8I) {
                variant = p->el[j].kind == K_C3D8I ? BL_HEX_INCOMPATIBLE : BL_HEX_FULL;
                break;
            }
        int ip = bl_model_add_part(p->m, p->parts[i], variant);
        if (ip < 0) return ip;   /* BL_ENOMEM stays BL_ENOMEM (found by test_fault_inject) */
    }
    return BL_OK;
}

/* Spring direction from SPRING1/SPRING2 dofs (translations only). */
static int spring_dir(inp *p, const pel *e, const psec *s, int *dir)
{
    char msg[BL_MSG_MAX];
    if (e->kind == K_SPRINGA || e->kind == K_DASHPOTA) {
        *dir = BL_DIR_AXIAL;
        return BL_OK;
    }
    int d2 = e->kind == K_SPRING2 ? s->dof2 : s->dof1;
    if (s->dof1 < 1 || s->dof1 > 3 || d2 != s->dof1) {
        snprintf(msg, sizeof msg, "*SPRING, ELSET=%s: expected one translational DOF (1-3, the "
                 "same at both nodes for SPRING2), found %d, %d", s->elset, s->dof1, s->dof2);
        return bl_inp_perr_at(p, s->file, s->line, BL_EUNSUP, msg);
    }
    *dir = s->dof1 - 1;
    return BL_OK;
}

static int fill_element(inp *p, const pel *e, bl_element *be)
{
    psec *s = &p->sec[e->sec];
    char msg[BL_MSG_MAX];
    memset(be, 0, sizeof *be);
    be->id = e->id;
    be->part = e->part;
    be->mat = be->sec = -1;
    be->nn = bl_inp_kind_nodes[e->kind];
    for (int j = 0; j < be->nn; j++) {
        be->n[j] = bl_inp_imap_get(&p->nodes, e->nid[j]);
        if (be->n[j] < 0) {
            snprintf(msg, sizeof msg, "element %d (%s): node %d is not defined (no *NODE line)",
                     e->id, bl_inp_kind_names[e->kind], e->nid[j]);
            return bl_inp_perr_at(p, e->file, e->line, BL_EINVAL, msg);
        }
    }
    switch (e->kind) {
    case K_C3D8:
    case K_C3D8I:
        be->type = BL_EL_HEX8;
        be->variant = e->kind == K_C3D8I ? BL_HEX_INCOMPATIBLE : BL_HEX_FULL;
        return section_material(p, s, &be->mat);
    case K_B31:
        be->type = BL_EL_BEAM2;
        be->sec = s->model_sec;
        return section_material(p, s, &be->mat);
    case K_MASS:
        be->type = BL_EL_MASS;
        be->m = s->value;
        return BL_OK;
    default:
        be->type = BL_EL_SPRING;
        if (e->kind == K_DASHPOTA) be->c = s->value;
        else be->k = s->value;
        return spring_dir(p, e, s, &be->dir);
    }
}

/* Model sections for every *BEAM SECTION, in file order (used or not). */
static int make_beam_sections(inp *p)
{
    for (int i = 0; i < p->nsec; i++) {
        psec *s = &p->sec[i];
        int mi, st;
        if (s->kind != S_BEAM) continue;
        if ((st = section_material(p, s, &mi)) || (st = beam_section_index(p, s, mi, &s->model_sec)))
            return st;
    }
    return BL_OK;
}

static int add_elements(inp *p)
{
    for (int i = 0; i < p->nel; i++) {
        bl_element be;
        int st = fill_element(p, &p->el[i], &be);
        if (st) return st;
        if (bl_model_add_element(p->m, &be) < 0) return wrap_at(p, p->el[i].file, p->el[i].line);
    }
    return BL_OK;
}

static int add_sets(inp *p)
{
    char msg[BL_MSG_MAX];
    for (int i = 0; i < p->nset; i++) {
        pset *s = &p->set[i];
        if (!strncmp(s->name, "_bl_", 4)) continue;  /* writer's helper sets */
        int *idx = bl_malloc(p->ctx, (size_t)(s->n ? s->n : 1) * sizeof(int));
        if (!idx) return BL_ENOMEM;
        for (int j = 0; j < s->n; j++) {
            idx[j] = bl_inp_imap_get(s->is_el ? &p->elems : &p->nodes, s->ids[j]);
            if (idx[j] < 0) {
                bl_free(p->ctx, idx);
                snprintf(msg, sizeof msg, "%s %s: %s %d is not defined", s->is_el ? "*ELSET" :
                         "*NSET", s->name, s->is_el ? "element" : "node", s->ids[j]);
                return bl_inp_perr_at(p, s->file, s->line, BL_EINVAL, msg);
            }
        }
        int st = bl_model_set_put(p->m, s->name, s->is_el, idx, s->n);
        bl_free(p->ctx, idx);
        if (st < 0) return wrap_at(p, s->file, s->line);
    }
    return BL_OK;
}

static int apply_one(inp *p, const pbc *b, int node)
{
    double v[6] = {0, 0, 0, 0, 0, 0};
    if (b->kind) {
        v[b->first - 1] = b->value;
        return bl_model_add_load(p->m, node, v);
    }
    unsigned mask = 0;
    for (int d = b->first - 1; d < b->last; d++) {
        mask |= 1u << d;
        v[d] = b->value;
    }
    return bl_model_fix(p->m, node, mask, v);
}

static int apply_bcs(inp *p)
{
    char msg[BL_MSG_MAX];
    for (int i = 0; i < p->nbc; i++) {
        const pbc *b = &p->bc[i];
        const char *kw = b->kind ? "*CLOAD" : "*BOUNDARY";
        int id, st;
        if (!bl_inp_to_int(b->target, &id)) {
            int node = bl_inp_imap_get(&p->nodes, id);
            if (node < 0) {
                snprintf(msg, sizeof msg, "%s: node %d is not defined", kw, id);
                return bl_inp_perr_at(p, b->file, b->line, BL_EINVAL, msg);
            }
            if ((st = apply_one(p, b, node))) return wrap_at(p, b->file, b->line);
            continue;
        }
        int si = bl_inp_find_pset(p, b->target, 0);
        if (si < 0) {
            snprintf(msg, sizeof msg, "%s: expected a node id or a node set name, found '%s'",
                     kw, b->target);
            return bl_inp_perr_at(p, b->file, b->line, BL_EINVAL, msg);
        }
        for (int j = 0; j < p->set[si].n; j++) {
            int node = bl_inp_imap_get(&p->nodes, p->set[si].ids[j]);
            if (node < 0) {
                snprintf(msg, sizeof msg, "%s: node %d of set %s is not defined", kw,
                         p->set[si].ids[j], p->set[si].name);
                return bl_inp_perr_at(p, b->file, b->line, BL_EINVAL, msg);
            }
            if ((st = apply_one(p, b, node))) return wrap_at(p, b->file, b->line);
        }
    }
    return BL_OK;
}

int bl_inp_resolve(inp *p)
{
    int st = resolve_materials(p);
    if (!st) st = assign_sections(p);
    if (!st) st = make_parts(p);
    if (!st) st = make_beam_sections(p);
    if (!st) st = add_elements(p);
    if (!st) st = add_sets(p);
    if (!st) st = apply_bcs(p);
    return st;
}
