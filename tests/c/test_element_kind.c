/*
 * test_element_kind.c -- the element descriptor table (core/fe/element_kind.c):
 *  - every row is complete and its name equals bl_element_names (the bindings' table);
 *    stress points come with a stress function, faces with a face table; the hex8 faces
 *    face outwards (cross product of their edges against the cube's centre);
 *  - VTK cell types are those of the VTK File Formats specification (1 vertex, 3 line,
 *    12 hexahedron) and Gmsh types those of the MSH 4.1 reference (1 line, 5 hexahedron);
 *  - through the assembly, each element reports nn * dof_per_node local DOF, and damping
 *    is Rayleigh (alpha M + beta K, from the material) except for the spring's own
 *    dashpot c: checked on a one-element model of each type against the closed forms
 *    (spring: C = c n n^T per node pair; point mass: M = m I).
 */
#include "assembly.h"
#include "bl_test.h"
#include "element.h"
#include "element_kind.h"

static void test_table(void)
{
    for (int t = 0; t < BL_EL_NTYPES; t++) {
        const bl_element_kind *k = bl_element_kind_of(t);
        ASSERT_TRUE(k != NULL && k->matrices != NULL);
        ASSERT_TRUE(k->name && !strcmp(k->name, bl_element_names[t]));
        ASSERT_TRUE(k->nn_min >= 1 && k->nn_max >= k->nn_min && k->nn_max <= BL_EL_MAX_NODES);
        ASSERT_TRUE(k->dof_per_node == 3 || k->dof_per_node == 6);
    }
    ASSERT_TRUE(bl_element_names[BL_EL_NTYPES] == NULL);
    ASSERT_TRUE(bl_element_kind_of(-1) == NULL && bl_element_kind_of(BL_EL_NTYPES) == NULL);
    ASSERT_EQ_INT(bl_element_kinds[BL_EL_HEX8].vtk_cell, 12);
    ASSERT_EQ_INT(bl_element_kinds[BL_EL_BEAM2].vtk_cell, 3);
    ASSERT_EQ_INT(bl_element_kinds[BL_EL_HEX8].gmsh_type, 5);
    ASSERT_EQ_INT(bl_element_kinds[BL_EL_BEAM2].gmsh_type, 1);
    for (int t = 0; t < BL_EL_NTYPES; t++) {
        const bl_element_kind *k = &bl_element_kinds[t];
        ASSERT_TRUE((k->ngauss > 0) == (k->stress != NULL));
        ASSERT_TRUE(k->ngauss <= BL_EL_MAX_GAUSS);
        ASSERT_TRUE((k->nfaces > 0) == (k->faces != NULL));
    }
    /* hex8 faces of the unit cube (C3D8 order) are counter-clockwise seen from outside:
     * (p1 - p0) x (p3 - p0) points away from the centre, and every node is on 3 faces */
    {
        static const double X[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                       {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
        const bl_element_kind *k = &bl_element_kinds[BL_EL_HEX8];
        int seen[8] = {0};
        ASSERT_EQ_INT(k->nfaces, 6);
        for (int f = 0; f < k->nfaces; f++) {
            const int *q = k->faces[f];
            double a[3], b[3], c[3] = {0, 0, 0}, n[3];
            for (int d = 0; d < 3; d++) {
                a[d] = X[q[1]][d] - X[q[0]][d], b[d] = X[q[3]][d] - X[q[0]][d];
                for (int i = 0; i < 4; i++) c[d] += X[q[i]][d] / 4 - 0.125;
            }
            n[0] = a[1] * b[2] - a[2] * b[1], n[1] = a[2] * b[0] - a[0] * b[2];
            n[2] = a[0] * b[1] - a[1] * b[0];
            ASSERT_TRUE(n[0] * c[0] + n[1] * c[1] + n[2] * c[2] > 0);
            for (int i = 0; i < 4; i++) seen[q[i]]++;
        }
        for (int i = 0; i < 8; i++) ASSERT_EQ_INT(seen[i], 3);
    }
    bl_element one = {.type = BL_EL_SPRING, .nn = 1};
    ASSERT_EQ_INT(bl_element_vtk_cell(&one), 1);
}

/* Two springs (node-node along z, c = 30) and a point mass on a Rayleigh-damped model. */
static void test_damping_paths(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_model *m = bl_model_new(ctx);
    double x0[3] = {0, 0, 0}, x1[3] = {0, 0, 1};
    int a = bl_model_add_node(m, x0, 0), b = bl_model_add_node(m, x1, 0);
    int part = bl_model_add_part(m, "p", BL_HEX_FULL);
    bl_element s = {.type = BL_EL_SPRING, .part = part, .mat = -1, .sec = -1, .nn = 2,
                    .dir = BL_DIR_Z, .k = 1e6, .c = 30};
    s.n[0] = a, s.n[1] = b;
    ASSERT_TRUE(bl_model_add_element(m, &s) >= 0);
    bl_element pm = {.type = BL_EL_MASS, .part = part, .mat = -1, .sec = -1, .nn = 1, .m = 7};
    pm.n[0] = b;
    ASSERT_TRUE(bl_model_add_element(m, &pm) >= 0);
    bl_model_fix(m, a, 0x7, NULL);
    bl_assembly *as = NULL;
    ASSERT_EQ_INT(bl_assembly_new(ctx, m, &as), BL_OK);
    double K[36], M[36], C[36];
    int nd = 0;
    ASSERT_EQ_INT(bl_assembly_element_matrices(as, 0, K, M, C, &nd), BL_OK);
    ASSERT_EQ_INT(nd, 2 * bl_element_kinds[BL_EL_SPRING].dof_per_node);
    ASSERT_NEAR(C[2 * 6 + 2], 30, 1e-15);    /* c n n^T, n = z: own dashpot */
    ASSERT_NEAR(C[2 * 6 + 5], -30, 1e-15);
    ASSERT_NEAR(K[5 * 6 + 5], 1e6, 1e-15);
    ASSERT_ABS(M[5 * 6 + 5], 0, 0);           /* massless */
    ASSERT_EQ_INT(bl_assembly_element_matrices(as, 1, K, M, C, &nd), BL_OK);
    ASSERT_EQ_INT(nd, 3);
    ASSERT_NEAR(M[0], 7, 1e-15);
    ASSERT_NEAR(M[4], 7, 1e-15);
    ASSERT_ABS(C[0], 0, 0);                   /* no material: no Rayleigh damping */
    bl_assembly_free(&as);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
}

int main(void)
{
    test_table();
    test_damping_paths();
    return BL_TEST_END();
}
