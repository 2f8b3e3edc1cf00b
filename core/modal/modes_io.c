/*
 * modes_io.c -- save/load of a bl_modes object in the BLMODES binary format.
 *
 * Layout (little-endian, IEEE-754 doubles; see docs/theory/modal.md §7):
 *   0   char[8]  magic "BLMODES\0"
 *   8   u32      version (BL_MODES_FILE_VERSION)
 *   12  u32      flags: bit0 rows[] present, bit1 cfull present
 *   16  i64      ndof, nmodes, nenrich
 *   40  u64      model fingerprint
 *   48  f64      orth_err, shift, sturm_shift
 *   72  i64      sturm_count
 *   80  f64[c]   lambda, resid, zeta, cdiag           (c = nmodes + nenrich)
 *       i64[ndof]  rows                                (if flag bit0)
 *       f64[c*c]   cfull, column-major                 (if flag bit1)
 *       f64[ndof*c] phi, column-major
 *   end u64      FNV-1a 64 of every byte before it
 * Files are written to "<path>.tmp" and renamed, so a failed save keeps the old file.
 */
#include "atomic.h"
#include "modes.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MODES_MAGIC "BLMODES"
#define MODES_HDR 80

uint64_t bl_fnv1a64(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;   /* FNV 64-bit prime */
    }
    return h;
}

static int host_little_endian(void)
{
    const uint32_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

typedef struct wstate {
    FILE *f;
    uint64_t h;
    int err;
} wstate;

static void wput(wstate *w, const void *p, size_t n)
{
    if (w->err || n == 0) return;
    if (fwrite(p, 1, n, w->f) != n) w->err = 1;
    w->h = bl_fnv1a64(w->h, p, n);
}

static void modes_write_body(wstate *w, const bl_modes *m)
{
    char magic[8] = MODES_MAGIC;
    uint32_t ver = BL_MODES_FILE_VERSION, flags = (m->rows ? 1u : 0u) | (m->cfull ? 2u : 0u);
    int64_t sz[3] = {m->ndof, m->nmodes, m->nenrich}, sc = m->sturm_count;
    double d3[3] = {m->orth_err, m->shift, m->sturm_shift};
    size_t c = (size_t)m->ncols;
    wput(w, magic, 8);
    wput(w, &ver, 4);
    wput(w, &flags, 4);
    wput(w, sz, sizeof sz);
    wput(w, &m->fingerprint, 8);
    wput(w, d3, sizeof d3);
    wput(w, &sc, 8);
    wput(w, m->lambda, c * 8);
    wput(w, m->resid, c * 8);
    wput(w, m->zeta, c * 8);
    wput(w, m->cdiag, c * 8);
    if (m->rows)
        for (int i = 0; i < m->ndof; i++) {
            int64_t r = m->rows[i];
            wput(w, &r, 8);
        }
    if (m->cfull) wput(w, m->cfull, c * c * 8);
    wput(w, m->phi, (size_t)m->ndof * c * 8);
}

int bl_modes_save(const bl_modes *m, const char *path)
{
    if (!host_little_endian())
        return bl_ctx_error(m->ctx, BL_EUNSUP, "modes save: big-endian hosts are not supported");
    bl_out *o = bl_out_open(m->ctx, path);
    if (!o) return m->ctx->status < 0 ? m->ctx->status : BL_EIO;   /* ENOMEM or EIO, named */
    wstate w = {bl_out_file(o), BL_FNV_OFFSET, 0};
    modes_write_body(&w, m);
    uint64_t h = w.h;
    if (!w.err && fwrite(&h, 8, 1, w.f) != 1) w.err = 1;
    if (w.err && !ferror(w.f)) {
        bl_out_close(o, 0);
        return bl_ctx_error(m->ctx, BL_EIO, "modes save: writing '%s' failed", path);
    }
    return bl_out_close(o, 1);
}

typedef struct rstate {
    const unsigned char *p;
    size_t pos, n;
} rstate;

static void rget(rstate *r, void *dst, size_t n)
{
    memcpy(dst, r->p + r->pos, n);
    r->pos += n;
}

/* Read the whole file into memory (the checksum needs every byte anyway). */
static int slurp(bl_ctx *ctx, const char *path, unsigned char **buf, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return bl_ctx_error(ctx, BL_EIO, "modes load: cannot open %s: %s", path, strerror(errno));
    long sz = -1;
    if (fseek(f, 0, SEEK_END) == 0) sz = ftell(f);
    if (sz < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return bl_ctx_error(ctx, BL_EIO, "modes load: cannot size %s", path);
    }
    *buf = bl_malloc(ctx, (size_t)sz + 1);
    if (!*buf) {
        fclose(f);
        return BL_ENOMEM;
    }
    size_t got = fread(*buf, 1, (size_t)sz, f);
    fclose(f);
    if (got != (size_t)sz) {
        bl_free(ctx, *buf);
        *buf = NULL;
        return bl_ctx_error(ctx, BL_EIO, "modes load: short read on %s", path);
    }
    *len = (size_t)sz;
    return BL_OK;
}

/* Validate the fixed header; fills sizes.  Returns status with a message naming path. */
static int check_header(bl_ctx *ctx, const char *path, const unsigned char *b, size_t len,
                        int64_t sz[3], uint32_t *flags)
{
    uint32_t ver;
    if (len < MODES_HDR + 8 || memcmp(b, MODES_MAGIC, 8) != 0)
        return bl_ctx_error(ctx, BL_EPARSE, "modes load: %s is not a ballast modes file "
                            "(bad magic or shorter than the header)", path);
    memcpy(&ver, b + 8, 4);
    memcpy(flags, b + 12, 4);
    memcpy(sz, b + 16, 24);
    if (ver != BL_MODES_FILE_VERSION)
        return bl_ctx_error(ctx, BL_EUNSUP, "modes load: %s has format version %u, this ballast "
                            "reads version %d", path, ver, BL_MODES_FILE_VERSION);
    /* each count bounded before their sum (two huge counts overflowed int64: found by
     * fuzzing); then nd * c * 8 <= 8e15 fits size_t */
    if (sz[0] <= 0 || sz[0] > 1000000000 || sz[1] < 0 || sz[2] < 0 || sz[1] > 1000000 ||
        sz[2] > 1000000 || sz[1] + sz[2] > 1000000)
        return bl_ctx_error(ctx, BL_EPARSE, "modes load: %s has corrupt sizes ndof=%lld "
                            "nmodes=%lld nenrich=%lld", path, (long long)sz[0],
                            (long long)sz[1], (long long)sz[2]);
    size_t c = (size_t)(sz[1] + sz[2]), nd = (size_t)sz[0];
    size_t want = MODES_HDR + 4 * c * 8 + ((*flags & 1u) ? nd * 8 : 0) +
                  ((*flags & 2u) ? c * c * 8 : 0) + nd * c * 8 + 8;
    if (len != want)
        return bl_ctx_error(ctx, BL_EPARSE, "modes load: %s is %zu bytes, the header promises "
                            "%zu (truncated or corrupt)", path, len, want);
    uint64_t h = bl_fnv1a64(BL_FNV_OFFSET, b, len - 8), hs;
    memcpy(&hs, b + len - 8, 8);
    if (h != hs)
        return bl_ctx_error(ctx, BL_EPARSE, "modes load: %s checksum mismatch (stored "
                            "%016llx, computed %016llx): the file is corrupt", path,
                            (unsigned long long)hs, (unsigned long long)h);
    return BL_OK;
}

static int modes_fill(bl_modes *m, rstate *r, uint32_t flags)
{
    size_t c = (size_t)m->ncols;
    int64_t sc;
    double d3[3];
    r->pos = 40;
    rget(r, &m->fingerprint, 8);
    rget(r, d3, sizeof d3);
    rget(r, &sc, 8);
    m->orth_err = d3[0];
    m->shift = d3[1];
    m->sturm_shift = d3[2];
    m->sturm_count = (int)sc;
    rget(r, m->lambda, c * 8);
    rget(r, m->resid, c * 8);
    rget(r, m->zeta, c * 8);
    rget(r, m->cdiag, c * 8);
    if (flags & 1u) {
        m->rows = bl_malloc(m->ctx, (size_t)m->ndof * sizeof(int));
        if (!m->rows) return BL_ENOMEM;
        for (int i = 0; i < m->ndof; i++) {
            int64_t v;
            rget(r, &v, 8);
            m->rows[i] = (int)v;
        }
    }
    if (flags & 2u) {
        m->cfull = bl_malloc(m->ctx, (c ? c * c : 1) * 8);
        if (!m->cfull) return BL_ENOMEM;
        rget(r, m->cfull, c * c * 8);
    }
    rget(r, m->phi, (size_t)m->ndof * c * 8);
    bl_modes_update_freq(m);
    return BL_OK;
}

int bl_modes_load(bl_ctx *ctx, const char *path, const uint64_t *expect_fp, bl_modes **out)
{
    *out = NULL;
    if (!host_little_endian())
        return bl_ctx_error(ctx, BL_EUNSUP, "modes load: big-endian hosts are not supported");
    unsigned char *buf = NULL;
    size_t len = 0;
    int64_t sz[3];
    uint32_t flags = 0;
    int st = slurp(ctx, path, &buf, &len);
    if (st) return st;
    if ((st = check_header(ctx, path, buf, len, sz, &flags)) != 0) {
        bl_free(ctx, buf);
        return st;
    }
    uint64_t fp;
    memcpy(&fp, buf + 40, 8);
    if (expect_fp && fp != *expect_fp) {
        bl_free(ctx, buf);
        return bl_ctx_error(ctx, BL_ESTATE, "modes load: %s was computed for model fingerprint "
                            "%016llx, this model is %016llx (stale modes file: recompute)", path,
                            (unsigned long long)fp, (unsigned long long)*expect_fp);
    }
    bl_modes *m = NULL;
    if ((st = bl_modes_new(ctx, (int)sz[0], (int)sz[1], (int)sz[2], &m)) == 0) {
        rstate r = {buf, 0, len};
        st = modes_fill(m, &r, flags);
    }
    bl_free(ctx, buf);
    if (st) {
        bl_modes_free(&m);
        return st;
    }
    *out = m;
    return BL_OK;
}
