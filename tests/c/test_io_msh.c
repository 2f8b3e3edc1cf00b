/*
 * test_io_msh.c -- the Gmsh .msh 4.1 reader.
 *
 *  1. tests/data/two_parts.msh (written by hand from the format description in the Gmsh
 *     manual): two hexahedra in two physical volumes, a physical curve of two lines, a
 *     physical surface of two quadrangles and a physical point.  Checked: counts, parts,
 *     element and node sets, skipped elements, materials/sections by group name, and the
 *     node order: Gmsh's reference hexahedron (nodes 0-3 counter-clockwise at zeta = -1,
 *     4-7 above) is the C3D8 order, so the unit cube must have the mass rho * 1 m^3 and
 *     no inverted-element error.
 *  2. A .msh written by meshio (an independent writer, python3-meshio) from a 2 x 2 x 1
 *     hex grid: node coordinates, connectivity and the total volume (rho * 2 m^3).
 *  3. Malformed files: each error names file:line and what was expected/found.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_test.h"
#include "io.h"
#include "model.h"

static bl_ctx *ctx;

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        perror(path);
        exit(2);
    }
    fputs(text, f);
    fclose(f);
}

static void add_materials(bl_model *m)
{
    bl_material a = {"Ballast", 1.5e8, 0.3, 1800, 0, 0}, b = {"Subgrade", 8e7, 0.35, 2000, 0, 0},
                r = {"Rail", 2.1e11, 0.3, 7850, 0, 0};
    bl_model_add_material(m, &a);
    bl_model_add_material(m, &b);
    bl_model_add_material(m, &r);
    bl_section s = {"Rail", 7.7e-3, 3.0e-5, 5.0e-6, 2.0e-6, 0.4, 0.4, {0, 0, 0}};
    bl_model_add_section(m, &s);
}

static int set_size(const bl_model *m, const char *name, int is_el)
{
    int i = bl_model_find_set(m, name, is_el);
    return i < 0 ? -1 : m->set[i].n;
}

static void test_two_parts(void)
{
    bl_model *m = bl_model_new(ctx);
    add_materials(m);
    int st = bl_io_read_msh(m, BL_SOURCE_DIR "/tests/data/two_parts.msh", BL_HEX_INCOMPATIBLE);
    if (st) printf("two_parts.msh: %s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, BL_OK);
    ASSERT_EQ_INT(m->nnodes, 12);
    ASSERT_EQ_INT(m->nel, 4);
    ASSERT_EQ_INT(m->npart, 3);
    if (st || m->nel != 4 || m->npart != 3) {
        bl_model_free(&m);
        return;
    }
    ASSERT_STR_CONTAINS(m->part[0].name, "Ballast");
    ASSERT_STR_CONTAINS(m->part[1].name, "Subgrade");
    ASSERT_STR_CONTAINS(m->part[2].name, "Rail");
    ASSERT_EQ_INT(m->el[0].type, BL_EL_HEX8);
    ASSERT_EQ_INT(m->el[0].variant, BL_HEX_INCOMPATIBLE);
    ASSERT_EQ_INT(m->el[0].mat, 0);
    ASSERT_EQ_INT(m->el[1].mat, 1);
    ASSERT_EQ_INT(m->el[2].type, BL_EL_BEAM2);
    ASSERT_EQ_INT(m->el[2].mat, 2);
    ASSERT_EQ_INT(m->el[2].sec, 0);
    ASSERT_EQ_INT(m->el[1].id, 2);
    ASSERT_EQ_INT(m->node_id[m->el[1].n[1]], 9);
    /* node order: unit cubes of density 1800 and 2000 */
    ASSERT_NEAR(bl_model_element_mass(m, 0), 1800.0, 1e-12);
    ASSERT_NEAR(bl_model_element_mass(m, 1), 2000.0, 1e-12);
    ASSERT_EQ_INT(set_size(m, "Ballast", 1), 1);
    ASSERT_EQ_INT(set_size(m, "Rail", 1), 2);
    ASSERT_EQ_INT(set_size(m, "Rail", 0), 3);
    ASSERT_EQ_INT(set_size(m, "Ballast", 0), 8);
    ASSERT_EQ_INT(set_size(m, "bottom face", 0), 6);
    ASSERT_EQ_INT(set_size(m, "bottom face", 1), -1);
    ASSERT_EQ_INT(set_size(m, "tip", 0), 1);
    int t = bl_model_find_set(m, "tip", 0);
    if (t >= 0) ASSERT_EQ_INT(m->node_id[m->set[t].items[0]], 11);
    double v;
    ASSERT_EQ_INT(bl_ctx_stat_get(ctx, "io.msh_skipped_elements", &v), 0);
    ASSERT_EQ_INT((int)v, 3);
    ASSERT_EQ_INT(bl_ctx_stat_get(ctx, "io.msh_skipped_sections", &v), 0);
    ASSERT_EQ_INT((int)v, 1);  /* $Comments */
    bl_model_free(&m);
    /* without materials named like the groups (and more than one): a clear error */
    m = bl_model_new(ctx);
    bl_material a = {"A", 1e9, 0.3, 1000, 0, 0}, b = {"B", 1e9, 0.3, 1000, 0, 0};
    bl_model_add_material(m, &a);
    bl_model_add_material(m, &b);
    ASSERT_EQ_INT(bl_io_read_msh(m, BL_SOURCE_DIR "/tests/data/two_parts.msh", 0), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "two_parts.msh:55: physical group 'Ballast' "
                        "(dimension 3): no material named 'Ballast'");
    bl_model_free(&m);
    bl_ctx_clear(ctx);
}

/* meshio (independent writer) -> .msh 4.1 ASCII -> ballast */
static void test_meshio(void)
{
    char cmd[2048], path[512];
    snprintf(path, sizeof path, "%s/meshio_grid.msh", BL_TEST_TMP);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/data/io_meshio.py write_msh %s",
             BL_SOURCE_DIR, path);
    int rc = system(cmd);
    if (rc) printf("FAIL: %s (python3-meshio is a test dependency)\n", cmd);
    ASSERT_EQ_INT(rc, 0);
    if (rc) return;
    bl_model *m = bl_model_new(ctx);
    bl_material a = {"any", 1e9, 0.3, 1000, 0, 0};
    bl_model_add_material(m, &a);
    int st = bl_io_read_msh(m, path, BL_HEX_FULL);
    if (st) printf("meshio_grid.msh: %s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, BL_OK);
    ASSERT_EQ_INT(m->nnodes, 18);
    ASSERT_EQ_INT(m->nel, 4);
    ASSERT_NEAR(bl_model_part_mass(m, -1), 1000.0 * 2.0, 1e-12);  /* 2 x 2 x 1 grid of 1 x 1 x 0.5 */
    /* node (i, j, k) of the script is tag 1 + i + 3 j + 9 k at (i, j, 0.5 k) */
    int n = bl_model_node_by_id(m, 1 + 2 + 3 * 1 + 9 * 1);
    ASSERT_TRUE(n >= 0);
    if (n >= 0) {
        ASSERT_NEAR(m->x[3 * n], 2.0, 0);
        ASSERT_NEAR(m->x[3 * n + 1], 1.0, 0);
        ASSERT_NEAR(m->x[3 * n + 2], 0.5, 0);
    }
    bl_model_free(&m);
}

static void expect_error(const char *name, const char *text, int status, int line,
                         const char *what)
{
    char path[512], where[600];
    snprintf(path, sizeof path, "%s/%s", BL_TEST_TMP, name);
    write_text(path, text);
    bl_model *m = bl_model_new(ctx);
    bl_material a = {"only", 1e9, 0.3, 1000, 0, 0};
    bl_section s = {"only", 7.7e-3, 3.0e-5, 5.0e-6, 2.0e-6, 0.4, 0.4, {0, 0, 0}};
    bl_model_add_material(m, &a);
    bl_model_add_section(m, &s);
    int st = bl_io_read_msh(m, path, BL_HEX_FULL);
    ASSERT_EQ_INT(st, status);
    snprintf(where, sizeof where, "%s:%d: ", name, line);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), where);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), what);
    bl_model_free(&m);
    bl_ctx_clear(ctx);
}

#define FMT "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
#define NODES1 "$Nodes\n1 2 1 2\n3 1 0 2\n1\n2\n0 0 0\n1 0 0\n$EndNodes\n"

static void test_errors(void)
{
    expect_error("bad_version.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", BL_EUNSUP, 2,
                 "expected version 4.1, found '2.2'");
    expect_error("bad_binary.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n", BL_EUNSUP, 2,
                 "expected file type 0 (ASCII), found 1");
    expect_error("bad_first.msh", "$Nodes\n", BL_EPARSE, 1, "expected $MeshFormat first");
    expect_error("bad_coord.msh", FMT "$Nodes\n1 2 1 2\n3 1 0 2\n1\n2\n0 0 0\n1 zz 0\n$EndNodes\n",
                 BL_EPARSE, 10, "expected a node coordinate (a number), found 'zz'");
    expect_error("bad_tet.msh", FMT NODES1 "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 1 2\n$EndElements\n",
                 BL_EUNSUP, 14, "element type 4 (4 nodes) is not supported");
    expect_error("bad_node.msh", FMT NODES1 "$Elements\n1 1 1 1\n1 1 1 1\n1 1 7\n$EndElements\n",
                 BL_EPARSE, 15, "element 1: node 7 is not defined in $Nodes");
    expect_error("bad_end.msh", FMT NODES1 "$Elements\n1 1 1 1\n1 1 1 1\n1 1 2\n$EndNodes\n",
                 BL_EPARSE, 16, "expected $EndElements, found '$EndNodes'");
    expect_error("bad_truncated.msh", FMT "$Nodes\n1 2 1 2\n3 1 0 2\n1\n", BL_EPARSE, 7,
                 "expected a node tag, found the end of the file");
    expect_error("bad_name.msh", FMT "$PhysicalNames\n1\n3 1 Ballast\n$EndPhysicalNames\n",
                 BL_EPARSE, 6, "expected a quoted name after '3 1', found 'Ballast'");
    expect_error("bad_dup.msh", FMT "$Nodes\n1 2 1 2\n3 1 0 2\n1\n1\n0 0 0\n1 0 0\n$EndNodes\n",
                 BL_EPARSE, 10, "node 1 is defined twice");
    /* fuzz_msh (long run): a point entity announcing 2^31 - 1 physical tags sized an 8 GB
     * array before reading them; refused by the bytes left */
    expect_error("bad_nphys.msh", FMT "$Entities\n1 0 0 0\n1 0 0 0 2147483647 1\n$EndEntities\n",
                 BL_EPARSE, 6, "2147483647 physical tags announced but the file has only");
    bl_model *m = bl_model_new(ctx);
    ASSERT_EQ_INT(bl_io_read_msh(m, BL_TEST_TMP "/no_such.msh", 0), BL_EIO);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "cannot open");
    bl_model_free(&m);
}

int main(void)
{
    ctx = bl_ctx_new();
    test_two_parts();
    test_meshio();
    test_errors();
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
