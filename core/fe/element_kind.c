/*
 * element_kind.c -- the element descriptor table (element_kind.h).  VTK cell types from
 * "VTK File Formats" (Kitware): 1 VTK_VERTEX, 3 VTK_LINE, 12 VTK_HEXAHEDRON (same node order
 * as C3D8).  Gmsh element types from the Gmsh reference manual (MSH 4.1): 1 2-node line,
 * 5 8-node hexahedron.
 */
#include "element_kind.h"

#include "element.h"

/* C3D8 local faces, counter-clockwise seen from outside for a positive Jacobian (nodes
 * 0-3 bottom, 4-7 top, CalculiX/Abaqus numbering). */
static const int hex8_faces[6][4] = {
    {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7},
};

const bl_element_kind bl_element_kinds[BL_EL_NTYPES] = {
    /* name      nn     dpn mat sec C  vtk gmsh matrices  ngauss stress faces */
    [BL_EL_BEAM2]  = {"beam",   2, 2, 6, 1, 1, 0, 3,  1, bl_beam_element,   0, NULL, 0, NULL},
    [BL_EL_HEX8]   = {"hex8",   8, 8, 3, 1, 0, 0, 12, 5, bl_hex8_element,   8, bl_hex8_element_stress,
                      6, hex8_faces},
    [BL_EL_SPRING] = {"spring", 1, 2, 3, 0, 0, 1, 3,  0, bl_spring_element, 0, NULL, 0, NULL},
    [BL_EL_MASS]   = {"mass",   1, 1, 3, 0, 0, 0, 1,  0, bl_mass_element,   0, NULL, 0, NULL},
};

const char *const bl_element_names[BL_EL_NTYPES + 1] = {"beam", "hex8", "spring", "mass", NULL};

const bl_element_kind *bl_element_kind_of(int type)
{
    return type >= 0 && type < BL_EL_NTYPES ? &bl_element_kinds[type] : NULL;
}

int bl_element_vtk_cell(const bl_element *e)
{
    const bl_element_kind *k = bl_element_kind_of(e->type);
    if (!k || e->nn < 2) return 1;
    return k->vtk_cell;
}
