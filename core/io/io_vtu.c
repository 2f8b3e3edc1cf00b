/*
 * io_vtu.c -- VTK XML UnstructuredGrid (.vtu) and collection (.pvd) writers, and the
 * writers go through the atomic output of atomic.h (write "<path>.tmp-<pid>", rename).
 *
 * Format: "VTK File Formats" (Kitware, VTK User's Guide, XML formats).  Cells: VTK_HEXAHEDRON
 * (12, same node order as C3D8), VTK_LINE (3) for beams and node-node springs, VTK_VERTEX
 * (1) for node-ground springs and point masses.  Binary output uses raw appended data: each
 * array is preceded by its byte count as UInt64 (header_type="UInt64"), offsets count bytes
 * from the character after the '_' that opens <AppendedData>.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic.h"
#include "element_kind.h"
#include "io.h"

/* ---- arrays of the .vtu --------------------------------------------------------------- */

enum { T_F64, T_I32, T_I64, T_U8 };
static const char *const type_names[] = {"Float64", "Int32", "Int64", "UInt8"};
static const size_t type_size[] = {8, 4, 8, 1};

typedef struct varr {
    char name[BL_NAME_MAX + 16];
    int type, ncomp;
    size_t n;                      /* number of values (tuples * ncomp) */
    const void *data;
    void *owned;
} varr;

static int is_little_endian(void)
{
    const uint16_t one = 1;
    return *(const unsigned char *)&one == 1;
}

/* XML attribute-safe copy of a user name. */
static void xml_name(char *dst, size_t cap, const char *s)
{
    size_t j = 0;
    for (; *s && j + 7 < cap; s++) {
        const char *rep = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;" :
                          *s == '"' ? "&quot;" : NULL;
        if (rep) {
            memcpy(dst + j, rep, strlen(rep));
            j += strlen(rep);
        } else {
            dst[j++] = *s;
        }
    }
    dst[j] = 0;
}

static void write_ascii(FILE *f, const varr *a)
{
    for (size_t i = 0; i < a->n; i++) {
        switch (a->type) {
        case T_F64: fprintf(f, "%.15g", ((const double *)a->data)[i]); break;
        case T_I32: fprintf(f, "%d", ((const int32_t *)a->data)[i]); break;
        case T_I64: fprintf(f, "%lld", (long long)((const int64_t *)a->data)[i]); break;
        default: fprintf(f, "%u", (unsigned)((const uint8_t *)a->data)[i]); break;
        }
        fputc((i + 1) % 12 == 0 || i + 1 == a->n ? '\n' : ' ', f);
    }
}

static void write_array_xml(FILE *f, const varr *a, int binary, uint64_t *offset)
{
    fprintf(f, "<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" ",
            type_names[a->type], a->name, a->ncomp);
    if (binary) {
        fprintf(f, "format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)*offset);
        *offset += 8 + (uint64_t)a->n * type_size[a->type];
    } else {
        fprintf(f, "format=\"ascii\">\n");
        write_ascii(f, a);
        fprintf(f, "</DataArray>\n");
    }
}

/* Arrays: [0] points, [1..3] connectivity/offsets/types, then point data, then cell data.
 * Returns the count, or a negative status. */
static int build_arrays(const bl_model *m, const bl_io_field *fields, int nfields, varr *a,
                        int *npd)
{
    bl_ctx *c = m->ctx;
    size_t ncon = 0;
    for (int i = 0; i < m->nel; i++) ncon += (size_t)m->el[i].nn;
    int64_t *con = bl_malloc(c, (ncon ? ncon : 1) * sizeof(int64_t));
    int64_t *off = bl_malloc(c, (size_t)(m->nel ? m->nel : 1) * sizeof(int64_t));
    uint8_t *typ = bl_malloc(c, (size_t)(m->nel ? m->nel : 1));
    int32_t *ci = bl_malloc(c, (size_t)(m->nel ? m->nel : 1) * 3 * sizeof(int32_t));
    if (!con || !off || !typ || !ci) {
        bl_free(c, con);
        bl_free(c, off);
        bl_free(c, typ);
        bl_free(c, ci);
        return BL_ENOMEM;
    }
    size_t k = 0;
    for (int i = 0; i < m->nel; i++) {
        const bl_element *e = &m->el[i];
        for (int j = 0; j < e->nn; j++) con[k++] = e->n[j];
        off[i] = (int64_t)k;
        typ[i] = (uint8_t)bl_element_vtk_cell(e);
        ci[i] = e->part;
        ci[m->nel + i] = e->type;
        ci[2 * m->nel + i] = e->id;
    }
    int n = 0;
    a[n++] = (varr){"Points", T_F64, 3, 3 * (size_t)m->nnodes, m->x, NULL};
    a[n++] = (varr){"connectivity", T_I64, 1, ncon, con, con};
    a[n++] = (varr){"offsets", T_I64, 1, (size_t)m->nel, off, off};
    a[n++] = (varr){"types", T_U8, 1, (size_t)m->nel, typ, typ};
    a[n++] = (varr){"node_id", T_I32, 1, (size_t)m->nnodes, m->node_id, NULL};
    for (int i = 0; i < nfields; i++)
        if (!fields[i].on_cells) {
            a[n] = (varr){"", T_F64, fields[i].ncomp,
                          (size_t)fields[i].ncomp * (size_t)m->nnodes, fields[i].data, NULL};
            xml_name(a[n++].name, sizeof a[0].name, fields[i].name);
        }
    *npd = n - 4;
    a[n++] = (varr){"part", T_I32, 1, (size_t)m->nel, ci, ci};
    a[n++] = (varr){"element_type", T_I32, 1, (size_t)m->nel, ci + m->nel, NULL};
    a[n++] = (varr){"element_id", T_I32, 1, (size_t)m->nel, ci + 2 * m->nel, NULL};
    for (int i = 0; i < nfields; i++)
        if (fields[i].on_cells) {
            a[n] = (varr){"", T_F64, fields[i].ncomp,
                          (size_t)fields[i].ncomp * (size_t)m->nel, fields[i].data, NULL};
            xml_name(a[n++].name, sizeof a[0].name, fields[i].name);
        }
    return n;
}

static int check_fields(const bl_model *m, const bl_io_field *fields, int nfields)
{
    for (int i = 0; i < nfields; i++) {
        const bl_io_field *f = &fields[i];
        if (!f->name || !f->name[0] || f->ncomp < 1 || f->ncomp > 9 || !f->data)
            return bl_ctx_error(m->ctx, BL_EINVAL, "vtu field %d ('%s'): needs a name, 1..9 "
                                "components and data", i + 1, f->name ? f->name : "");
        size_t n = (size_t)f->ncomp * (size_t)(f->on_cells ? m->nel : m->nnodes);
        for (size_t j = 0; j < n; j++)
            if (!isfinite(f->data[j]))
                return bl_ctx_error(m->ctx, BL_EINVAL, "vtu field '%s': value %zu of %s %zu is "
                                    "not finite", f->name, j % (size_t)f->ncomp + 1,
                                    f->on_cells ? "element" : "node", j / (size_t)f->ncomp + 1);
    }
    return BL_OK;
}

static void write_vtu_body(FILE *f, const bl_model *m, varr *a, int n, int npd, int binary)
{
    uint64_t off = 0;
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
            "byte_order=\"%s\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
            "<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n",
            is_little_endian() ? "LittleEndian" : "BigEndian", m->nnodes, m->nel);
    fprintf(f, "<PointData Scalars=\"node_id\">\n");
    for (int i = 4; i < 4 + npd; i++) write_array_xml(f, &a[i], binary, &off);
    fprintf(f, "</PointData>\n<CellData Scalars=\"part\">\n");
    for (int i = 4 + npd; i < n; i++) write_array_xml(f, &a[i], binary, &off);
    fprintf(f, "</CellData>\n<Points>\n");
    write_array_xml(f, &a[0], binary, &off);
    fprintf(f, "</Points>\n<Cells>\n");
    for (int i = 1; i < 4; i++) write_array_xml(f, &a[i], binary, &off);
    fprintf(f, "</Cells>\n</Piece>\n</UnstructuredGrid>\n");
    if (binary) {
        /* same order as the offsets above: point data, cell data, points, cells */
        fprintf(f, "<AppendedData encoding=\"raw\">\n_");
        int order[64], k = 0;
        for (int i = 4; i < n; i++) order[k++] = i;
        for (int i = 0; i < 4; i++) order[k++] = i;
        for (int j = 0; j < k; j++) {
            const varr *v = &a[order[j]];
            uint64_t bytes = (uint64_t)v->n * type_size[v->type];
            fwrite(&bytes, sizeof bytes, 1, f);
            if (bytes) fwrite(v->data, type_size[v->type], v->n, f);
        }
        fprintf(f, "\n</AppendedData>\n");
    }
    fprintf(f, "</VTKFile>\n");
}

int bl_io_write_vtu(const bl_model *m, const char *path, const bl_io_field *fields,
                    int nfields, int binary)
{
    if (nfields < 0 || nfields > 48)
        return bl_ctx_error(m->ctx, BL_EINVAL, "vtu '%s': %d fields (at most 48)", path, nfields);
    int st = check_fields(m, fields, nfields), npd = 0;
    if (st) return st;
    varr a[64];
    int n = build_arrays(m, fields, nfields, a, &npd);
    if (n < 0) return n;
    bl_out *o = bl_out_open(m->ctx, path);
    if (o) {
        write_vtu_body(bl_out_file(o), m, a, n, npd, binary);
        st = bl_out_close(o, 1);
    } else {
        st = m->ctx->status < 0 ? m->ctx->status : BL_EIO;   /* BL_ENOMEM stays */
    }
    for (int i = 0; i < n; i++) bl_free(m->ctx, a[i].owned);
    return st;
}

int bl_io_write_pvd(bl_ctx *ctx, const char *path, const char *const *files,
                    const double *times, int n)
{
    for (int i = 0; i < n; i++)
        if (!files[i] || !files[i][0] || !isfinite(times[i]))
            return bl_ctx_error(ctx, BL_EINVAL, "pvd '%s': entry %d needs a file name and a "
                                "finite time", path, i + 1);
    bl_out *o = bl_out_open(ctx, path);
    if (!o) return ctx->status < 0 ? ctx->status : BL_EIO;   /* BL_ENOMEM stays */
    FILE *f = bl_out_file(o);
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
            "byte_order=\"%s\">\n<Collection>\n", is_little_endian() ? "LittleEndian" :
            "BigEndian");
    for (int i = 0; i < n; i++) {
        char name[4096];
        xml_name(name, sizeof name, files[i]);
        fprintf(f, "<DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s\"/>\n", times[i],
                name);
    }
    fprintf(f, "</Collection>\n</VTKFile>\n");
    return bl_out_close(o, 1);
}
