/*
 * profile_read.c -- readers for profile files: SIMPACK .prr/.prw and plain y,z tables.
 * Every error names path:line and what was found.  Format and processing order: see
 * profile.c.
 */
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_profile.h"

typedef struct reader {
    bl_ctx *ctx;
    const char *path;
    int n, cap;
    double *y, *z, *w;
    int simpack;               /* 1: SIMPACK format */
    int type;                  /* header type: 0 rail, 1 wheel, -1 none */
    double smooth, shift_y, shift_z, rotate, ymin, ymax, zmin, zmax, lenf, angf, dmin;
    int mirror_y, mirror_z, inversion;
    int in_header;             /* inside header.begin ... header.end */
} reader;

static int add_point(reader *r, double y, double z, double w)
{
    if (r->n == r->cap) { /* three parallel arrays of one capacity */
        int cy = r->cap, cz = r->cap, cw = r->cap, st;
        if ((st = bl_grow(r->ctx, (void **)&r->y, &cy, r->n + 1, sizeof(double), "points")) ||
            (st = bl_grow(r->ctx, (void **)&r->z, &cz, r->n + 1, sizeof(double), "points")) ||
            (st = bl_grow(r->ctx, (void **)&r->w, &cw, r->n + 1, sizeof(double), "points")))
            return st;
        r->cap = cy;
    }
    r->y[r->n] = y;
    r->z[r->n] = z;
    r->w[r->n] = w;
    r->n++;
    return BL_OK;
}

/* Strip comments and surrounding blanks in place; returns the trimmed start. */
static char *trim(char *s, int simpack)
{
    while (isspace((unsigned char)*s)) s++;
    if (*s == '%' || *s == '#' || *s == '!') return s + strlen(s);
    char *c = strchr(s, '!');
    if (c) *c = 0;
    if (!simpack && (c = strchr(s, '#'))) *c = 0;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) s[--n] = 0;
    return s;
}

/* Parse "y z [w]" (separators blank, tab, comma, semicolon).  Returns count parsed. */
static int parse_numbers(const char *s, double *v, int maxv)
{
    int k = 0;
    while (*s && k < maxv + 1) {
        while (*s && (isspace((unsigned char)*s) || *s == ',' || *s == ';')) s++;
        if (!*s) break;
        char *end;
        double x = strtod(s, &end);
        if (end == s) return -1;
        if (k < maxv) v[k] = x;
        k++;
        s = end;
    }
    return k;
}

static int set_key(reader *r, const char *key, const char *val, int line)
{
    struct { const char *k; double *d; int *i; } keys[] = {
        {"approx.smooth", &r->smooth, NULL}, {"shift.y", &r->shift_y, NULL},
        {"shift.z", &r->shift_z, NULL},     {"rotate", &r->rotate, NULL},
        {"bound.y.min", &r->ymin, NULL},    {"bound.y.max", &r->ymax, NULL},
        {"bound.z.min", &r->zmin, NULL},    {"bound.z.max", &r->zmax, NULL},
        {"units.len.f", &r->lenf, NULL},    {"units.ang.f", &r->angf, NULL},
        {"point.dist.min", &r->dmin, NULL}, {"mirror.y", NULL, &r->mirror_y},
        {"mirror.z", NULL, &r->mirror_z},   {"inversion", NULL, &r->inversion},
        {"type", NULL, r->in_header ? &r->type : NULL},
    };
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        if (strcmp(key, keys[i].k) != 0) continue;
        char *end;
        double x = strtod(val, &end);
        while (isspace((unsigned char)*end)) end++;
        if (end == val || *end)
            return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: '%s' needs a number, found '%s'",
                                r->path, line, key, val);
        if (keys[i].i && !(x >= INT_MIN && x <= INT_MAX && x == floor(x)))
            return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: '%s' needs an integer, found '%s'",
                                r->path, line, key, val);   /* (int) of 6e37 is undefined */
        if (!keys[i].i && !isfinite(x))
            return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: '%s' needs a finite number, found "
                                "'%s'", r->path, line, key, val);
        if (keys[i].d) *keys[i].d = x;
        else if (keys[i].i) *keys[i].i = (int)x;
        return BL_OK;
    }
    return BL_OK;   /* other SIMPACK keys (file, comment, ...) are not needed */
}

/* One line of a SIMPACK file; state: 0 outside points, 1 inside point block. */
static int simpack_line(reader *r, char *s, int line, int *state, int *pline)
{
    if (*state == 1) {
        if (strncmp(s, "point.end", 9) == 0) {
            *state = 2;
            return BL_OK;
        }
        double v[3];
        int k = parse_numbers(s, v, 3);
        if (k < 2 || k > 3)
            return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: expected 'y z [weight]' in the "
                                "point block, found '%s'", r->path, line, s);
        return add_point(r, v[0], v[1], k == 3 ? v[2] : 1.0);
    }
    if (strncmp(s, "point.begin", 11) == 0) {
        if (*state == 2)
            return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: second point block", r->path, line);
        *state = 1;
        *pline = line;
        return BL_OK;
    }
    if (strncmp(s, "header.begin", 12) == 0) r->in_header = 1;
    if (strncmp(s, "header.end", 10) == 0) r->in_header = 0;
    char *eq = strchr(s, '=');
    if (!eq) return BL_OK;              /* header.begin, spline.end, ... */
    *eq = 0;
    char *key = trim(s, 1), *val = trim(eq + 1, 1);
    return set_key(r, key, val, line);
}

static int parse_file(reader *r, FILE *f)
{
    char buf[4096];
    int line = 0, state = 0, pline = 0, st = BL_OK;
    while (!st && fgets(buf, sizeof buf, f)) {
        line++;
        size_t len = strlen(buf);
        if (len == sizeof buf - 1 && buf[len - 1] != '\n')
            return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: line too long", r->path, line);
        char *s = trim(buf, r->simpack);
        if (!*s) continue;
        if (r->simpack) {
            st = simpack_line(r, s, line, &state, &pline);
        } else {
            double v[3];
            int k = parse_numbers(s, v, 3);
            if (k < 2 || k > 3)
                return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: expected 'y z' (two numbers), "
                                    "found '%s'", r->path, line, s);
            st = add_point(r, v[0], v[1], k == 3 ? v[2] : 1.0);
        }
    }
    if (st) return st;
    if (r->simpack && state == 0)
        return bl_ctx_error(r->ctx, BL_EPARSE, "%s: no 'point.begin' block found", r->path);
    if (r->simpack && state == 1)
        return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: point block opened here is not closed "
                            "by 'point.end'", r->path, pline);
    if (r->n < 3)
        return bl_ctx_error(r->ctx, BL_EPARSE, "%s:%d: only %d profile points (need >= 3)",
                            r->path, line, r->n);
    return BL_OK;
}

/* SIMPACK processing steps 1..6 in user units (see profile.c). */
static void process(reader *r)
{
    int m = 0;
    for (int i = 0; i < r->n; i++) {
        double y = r->y[i], z = r->z[i];
        if (r->dmin > 0 && m && hypot(y - r->y[m - 1], z - r->z[m - 1]) < r->dmin) continue;
        y += r->shift_y;
        z += r->shift_z;
        if (r->rotate != 0) {
            double a = r->rotate / (r->angf > 0 ? r->angf : 1.0), c = cos(a), s = sin(a);
            double yy = c * y - s * z, zz = s * y + c * z;
            y = yy, z = zz;
        }
        if (r->ymin < r->ymax && (y < r->ymin || y > r->ymax)) continue;
        if (r->zmin < r->zmax && (z < r->zmin || z > r->zmax)) continue;
        if (r->mirror_y) y = -y;
        if (r->mirror_z) z = -z;
        r->y[m] = y, r->z[m] = z, r->w[m] = r->w[i];
        m++;
    }
    r->n = m;
    if (r->inversion)
        for (int i = 0; i < m / 2; i++) {
            double t = r->y[i]; r->y[i] = r->y[m - 1 - i]; r->y[m - 1 - i] = t;
            t = r->z[i]; r->z[i] = r->z[m - 1 - i]; r->z[m - 1 - i] = t;
        }
}

static int kind_from(const reader *r, const char *path, int given)
{
    if (given != BL_PROFILE_UNKNOWN) return given;
    if (r->type == 0) return BL_PROFILE_RAIL;
    if (r->type == 1) return BL_PROFILE_WHEEL;
    size_t n = strlen(path);
    if (n > 4 && strcmp(path + n - 4, ".prr") == 0) return BL_PROFILE_RAIL;
    if (n > 4 && strcmp(path + n - 4, ".prw") == 0) return BL_PROFILE_WHEEL;
    return BL_PROFILE_UNKNOWN;
}

static int detect_simpack(FILE *f)
{
    char buf[4096];
    int found = 0;
    for (int i = 0; i < 200 && fgets(buf, sizeof buf, f); i++)
        if (strstr(buf, "header.begin") || strstr(buf, "spline.begin") ||
            strstr(buf, "point.begin")) {
            found = 1;
            break;
        }
    rewind(f);
    return found;
}

static int build(reader *r, const bl_profile_opts *o, bl_profile **out)
{
    process(r);
    double unit = o->unit > 0 ? o->unit : (r->simpack && r->lenf > 0 ? 1.0 / r->lenf : 1e-3);
    for (int i = 0; i < r->n; i++) {
        r->y[i] *= unit * (o->mirror_y ? -1.0 : 1.0);
        r->z[i] *= r->simpack ? -unit : unit;       /* SIMPACK z is downwards */
    }
    double smooth = o->smooth >= 0 ? o->smooth : (r->simpack ? r->smooth : 0.0);
    const char *base = strrchr(r->path, '/');
    int st = bl_profile_from_points(r->ctx, r->n, r->y, r->z, smooth,
                                    kind_from(r, r->path, o->kind), base ? base + 1 : r->path,
                                    out);
    if (st) bl_ctx_wrap(r->ctx, "%s: ", r->path);
    return st;
}

int bl_profile_read(bl_ctx *ctx, const char *path, const bl_profile_opts *o_in,
                    bl_profile **out)
{
    *out = NULL;
    bl_profile_opts o;
    if (o_in) o = *o_in;
    else bl_profile_opts_default(&o);
    FILE *f = fopen(path, "r");
    if (!f) return bl_ctx_error(ctx, BL_EIO, "cannot open profile file '%s'", path);
    reader r = {.ctx = ctx, .path = path, .type = -1, .ymin = 1, .ymax = 0, .zmin = 1,
                .zmax = 0, .lenf = 1000.0, .angf = 1.0};
    r.simpack = detect_simpack(f);
    int st = parse_file(&r, f);
    fclose(f);
    if (!st) st = build(&r, &o, out);
    bl_free(ctx, r.y);
    bl_free(ctx, r.z);
    bl_free(ctx, r.w);
    return st;
}
