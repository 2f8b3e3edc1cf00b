/*
 * test_ccx_cantilever.h -- the imported-model case several tests compare with CalculiX:
 * a distorted 16 x 4 x 5 C3D8 (or C3D8I) steel cantilever block written as an .inp mesh
 * (write_mesh), and ccx 2.20 *FREQUENCY (SPOOLES) on a job that includes it (run_ccx, the
 * eigenvalues from the .dat file).  Used by test_modal_ccx.c (serial solver) and
 * tests/mpi/test_modal_slepc.c (the SLEPc backend).
 */
#ifndef BL_TEST_CCX_CANTILEVER_H
#define BL_TEST_CCX_CANTILEVER_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NX 16
#define NY 4
#define NZ 5
#define NMODES 20

static inline int nid(int i, int j, int k) { return 1 + i + (NX + 1) * (j + (NY + 1) * k); }

/* Mesh file (imported by ballast, included by the ccx job). */
static inline void write_mesh(const char *path, const char *type)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "*NODE\n");
    for (int k = 0; k <= NZ; k++)
        for (int j = 0; j <= NY; j++)
            for (int i = 0; i <= NX; i++) {
                double x = 1.6 * i / NX, y = 0.4 * j / NY, z = 0.5 * k / NZ;
                if (i > 0 && i < NX && j > 0 && j < NY) y += 0.012 * sin(3.0 * i + k);
                if (k > 0 && k < NZ) z += 0.01 * cos(2.0 * i + j);
                fprintf(f, "%d, %.12g, %.12g, %.12g\n", nid(i, j, k), x, y, z);
            }
    fprintf(f, "*ELEMENT, TYPE=%s, ELSET=BLOCK\n", type);
    int e = 1;
    for (int k = 0; k < NZ; k++)
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++)
                fprintf(f, "%d, %d, %d, %d, %d, %d, %d, %d, %d\n", e++, nid(i, j, k),
                        nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
                        nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1),
                        nid(i, j + 1, k + 1));
    fprintf(f, "*NSET, NSET=ROOT\n");
    for (int k = 0; k <= NZ; k++)
        for (int j = 0; j <= NY; j++) fprintf(f, "%d,\n", nid(0, j, k));
    fprintf(f, "*MATERIAL, NAME=STEEL\n*ELASTIC\n210e9, 0.3\n*DENSITY\n7850\n");
    fprintf(f, "*SOLID SECTION, ELSET=BLOCK, MATERIAL=STEEL\n*BOUNDARY\nROOT, 1, 3\n");
    fclose(f);
}

/* Run ccx on <job>.inp = *INCLUDE of the mesh + *FREQUENCY; eigenvalues [rad^2/s^2]. */
static inline int run_ccx(const char *job, const char *mesh, double *eig)
{
    char path[1024], cmd[2048], line[512];
    snprintf(path, sizeof path, "%s/%s.inp", BL_TEST_TMP, job);
    FILE *f = fopen(path, "w");
    fprintf(f, "*INCLUDE, INPUT=%s\n*STEP\n*FREQUENCY, SOLVER=SPOOLES\n%d\n*END STEP\n", mesh,
            NMODES);
    fclose(f);
    snprintf(cmd, sizeof cmd, "cd '%s' && OMP_NUM_THREADS=1 ccx -i %s > %s.log 2>&1",
             BL_TEST_TMP, job, job);
    if (system(cmd) != 0) return -1;
    snprintf(path, sizeof path, "%s/%s.dat", BL_TEST_TMP, job);
    f = fopen(path, "r");
    if (!f) return -1;
    int mode = 0, skip = 0, n = 0, a;
    double v;
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "E I G E N V A L U E   O U T P U T")) { mode = 1; skip = 4; continue; }
        if (strstr(line, "P A R T I C I P A T I O N")) mode = 0;
        if (mode && skip > 0) { skip--; continue; }
        if (mode && sscanf(line, "%d %lf", &a, &v) == 2 && a >= 1 && a <= NMODES) {
            eig[a - 1] = v;
            n++;
        }
    }
    fclose(f);
    return n == NMODES ? 0 : -2;
}

#endif
