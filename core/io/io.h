/*
 * io.h -- mesh import and export: Abaqus/CalculiX .inp (subset), Gmsh .msh 4.1 ASCII,
 * VTK XML .vtu (UnstructuredGrid) and .pvd time series.
 *
 *   io_inp.c  .inp reader and writer (round trip: read(write(m)) reproduces m)
 *   io_msh.c  .msh 4.1 ASCII reader (hexahedra and 2-node lines, physical groups)
 *   io_vtu.c  .vtu writer (ASCII or raw appended binary) with nodal/cell fields, .pvd
 *
 * Readers add to an existing model (normally empty) so that a caller may first put
 * materials and sections into it (the .msh format carries none).  On error they return a
 * negative status with a message "file:LINE: expected ..., found ..." in the model's
 * context; the model is then left partially filled and should be discarded.
 * Writers write to "<path>.tmp-<pid>" and rename it to path when complete, so a failed
 * write never leaves a partial file and never destroys an earlier result.
 * The supported subsets are described in docs/theory/io.md.
 */
#ifndef BL_IO_H
#define BL_IO_H

#include "ctx.h"
#include "model.h"

/* Read an Abaqus/CalculiX input file into m (see docs/theory/io.md for the keywords).
 * Parts are the ELSET= names of the *ELEMENT blocks; *NSET and *ELSET become sets.
 * *BOUNDARY fixes DOF, *CLOAD adds nodal loads, *DLOAD GRAV sets gravity.  Errors name
 * the file and line (BL_EPARSE), unknown element types and keywords (BL_EUNSUP), missing
 * materials or sections (BL_EINVAL), and unreadable files (BL_EIO). */
/* m->incompatible_dofs is left as the caller set it (bl_model_new: condensed, the same
 * default as for .msh and built models; BL_INCOMPAT_GLOBAL reproduces ccx's C3D8I modes,
 * model.h).  A deck without nodes is an error (file:1: an empty model). */
int bl_io_read_inp(bl_model *m, const char *path);

/* Read a Gmsh .msh 4.1 ASCII file into m.  Hexahedra (type 5) and 2-node lines (type 1)
 * become BL_EL_HEX8 / BL_EL_BEAM2 elements; points (type 15) and surface elements are
 * counted and skipped (reported in the ctx stat "io.msh_skipped"); other volume types are
 * errors.  Each element's part is its entity's first physical group (named from
 * $PhysicalNames, else "dim<d>_<tag>"); every physical group also becomes an element set
 * and a node set of the same name.  Materials and beam sections are taken from the model
 * by the part's name, or the model's only material/section when there is exactly one;
 * hex_variant is the formulation for the hexes (BL_HEX_FULL or BL_HEX_INCOMPATIBLE). */
int bl_io_read_msh(bl_model *m, const char *path, int hex_variant);

/* Read by extension (.inp or .msh, case-insensitive) into m; BL_EUNSUP otherwise. */
int bl_io_read(bl_model *m, const char *path);

/* Read a whole file into a NUL-terminated buffer (*out, free with bl_free).  BL_EIO with
 * the system's reason if it cannot be read. */
int bl_io_read_text(bl_ctx *ctx, const char *path, char **out);

/* Write m as an .inp file that bl_io_read_inp reads back into an equal model (nodes with
 * their ids, elements with ids/part/material/section/variant, materials, sections, sets,
 * fixed DOF with values, nodal loads, gravity).  Springs and point masses are written as
 * SPRING1/SPRING2/SPRINGA/DASHPOTA and MASS elements. */
int bl_io_write_inp(const bl_model *m, const char *path);

/* A field to write into a .vtu: `ncomp` values per node (on_cells = 0) or per element
 * (on_cells = 1), stored contiguously (data[i*ncomp + c]).  Borrowed. */
typedef struct bl_io_field {
    const char *name;
    int ncomp;
    int on_cells;
    const double *data;
} bl_io_field;

/* Write m as a VTK XML UnstructuredGrid: points, cells (hex 12, beam/spring 3,
 * ground spring/mass 1), cell data "part" (0-based part index), "element_type" (BL_EL_*),
 * "element_id", point data "node_id", plus the given fields.  binary = 0: ASCII,
 * 1: raw appended binary (UInt64 byte-count headers, host byte order declared in the
 * file).  Field lengths are checked only by their declared ncomp: the caller provides
 * nnodes*ncomp (or nel*ncomp) values.  Vector fields have ncomp 3. */
int bl_io_write_vtu(const bl_model *m, const char *path, const bl_io_field *fields,
                    int nfields, int binary);

/* Write a ParaView .pvd collection listing n datasets (file names as given, usually
 * relative to the .pvd's directory) with their times [s]. */
int bl_io_write_pvd(bl_ctx *ctx, const char *path, const char *const *files,
                    const double *times, int n);


#endif
