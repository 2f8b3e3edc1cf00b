/*
 * render.h -- off-screen 3D rendering of FE models with OSMesa (no display, no GPU).
 *
 * The renderer works on plain arrays so that it depends on core/ only:
 *   bl_scene    node coordinates, hexahedra (C3D8 order) from which the exterior faces are
 *               extracted once (faces used by exactly one hex), beam and spring lines, and
 *               a "cell id" per hex / line so that element (cell) fields can be looked up.
 *   bl_camera   a preset or free camera, resolved against the scene's bounding box into a
 *               bl_view (matrices + viewport) that also projects points for annotations.
 *   bl_render_opts  what to draw in one frame: displacement and scale, a nodal or cell
 *               scalar field with its colour map and range, edges, lighting, colour bar,
 *               title, annotation lines, a wheel-position marker.
 *   bl_renderer owns the OSMesa context and buffers, reused across the frames of a sequence.
 * bl_scene_from_model (scene_model.c) builds a scene from a bl_model.
 *
 * Units: coordinates and displacements in metres; the field in whatever unit its label
 * names.  Image pixels: row 0 at the top (image.h).
 */
#ifndef BL_RENDER_H
#define BL_RENDER_H

#include <stddef.h>

#include "ctx.h"
#include "image.h"

struct bl_model;

/* ---- scene ------------------------------------------------------------------------ */

typedef struct bl_scene bl_scene;

enum { BL_LINE_BEAM = 0, BL_LINE_SPRING = 1 };
enum { BL_LOC_NODE = 0, BL_LOC_CELL = 1 };

/* Build a scene.  x: 3*nnodes coordinates [m] (copied).  hex: 8*nhex node indices in C3D8
 * order (0-based); hex_cell: cell id of each hex (NULL: its index); hex_part: part of each
 * hex (NULL: 0).  ncells: number of cell ids (cell fields must have this length; 0 means
 * nhex).  Exterior faces are the quadrilaterals used by exactly one hex (hash of the sorted
 * face nodes), oriented outwards for hexes with a positive Jacobian.  BL_EINVAL naming the
 * hex and node for an index out of range. */
int bl_scene_new(bl_ctx *ctx, int nnodes, const double *x, int nhex, const int *hex,
                 const int *hex_cell, const int *hex_part, int ncells, bl_scene **out);
void bl_scene_free(bl_scene **s);
/* Add lines of a kind (BL_LINE_BEAM / BL_LINE_SPRING): conn 2*n node indices, the second may
 * be -1 for a spring to ground (drawn as a short vertical stub); cell and part may be NULL. */
int bl_scene_add_lines(bl_scene *s, int kind, int n, const int *conn, const int *cell,
                       const int *part);
/* Counts. */
int bl_scene_nnodes(const bl_scene *s);
int bl_scene_ncells(const bl_scene *s);
int bl_scene_nfaces(const bl_scene *s);
int bl_scene_nlines(const bl_scene *s, int kind);
/* Exterior face i: 4 node indices (outward, counter-clockwise seen from outside), its cell. */
void bl_scene_face(const bl_scene *s, int i, int nodes[4], int *cell);
/* Bounding box {xmin,ymin,zmin,xmax,ymax,zmax} of the drawn nodes (of part `part`, -1 for
 * all), displaced by scale*disp when disp is not NULL.  Returns BL_EINVAL when no drawn
 * node belongs to the part. */
int bl_scene_bbox(const bl_scene *s, const double *disp, double scale, int part,
                  double box[6]);
/* Bounding box of the "flexible part" of the scene, what the default camera frames: the
 * core is the solid (nodes of exterior faces) if there is one, else the springs (a beam
 * track on discrete supports), else everything; the box is the core's, grown by every
 * other drawn node whose undeformed (x, y) lies within the core's undeformed x-y extent
 * (rails and sleepers on the solid are in, rigid rail ends running on along x are out).
 * Displaced by scale*disp like bl_scene_bbox.  BL_EINVAL for an empty scene. */
int bl_scene_bbox_flexible(const bl_scene *s, const double *disp, double scale,
                           double box[6]);
/* Outline edges: exterior-face edges between faces of different parts, at a crease
 * sharper than 30 degrees (undeformed geometry), or not shared by exactly two faces.
 * bl_scene_build_outlines finds them once and keeps them in the scene (a frame with
 * outlines on finds them itself when they were not built: build once for a sequence);
 * bl_scene_noutlines returns their number (building them if needed; -1 on failure). */
int bl_scene_build_outlines(bl_scene *s);
int bl_scene_noutlines(bl_scene *s);
/* Scene of a model: its HEX8 elements, beams and springs; cell id = element index,
 * part = element part. */
int bl_scene_from_model(bl_ctx *ctx, const struct bl_model *m, bl_scene **out);

/* ---- camera ----------------------------------------------------------------------- */

enum { BL_CAM_ISO = 0, BL_CAM_SIDE, BL_CAM_TOP, BL_CAM_FRONT, BL_CAM_FOLLOW, BL_CAM_FREE };

typedef struct bl_camera {
    int preset;          /* BL_CAM_*; the presets look at the centre of the framed box */
    int perspective;     /* 0 orthographic (default), 1 perspective */
    double eye[3];       /* BL_CAM_FREE: eye position [m] */
    double target[3];    /* BL_CAM_FREE: point looked at [m] */
    double up[3];        /* BL_CAM_FREE: up vector (0,0,0 -> +z) */
    double fov_deg;      /* perspective: vertical field of view [deg] (0 -> 30) */
    double zoom;         /* magnification (0 -> 1): > 1 frames a smaller region */
    int has_box;         /* frame box[] instead of the default framing */
    int frame_all;       /* default framing: 0 the flexible part (bl_scene_bbox_flexible),
                            1 everything drawn */
    double box[6];       /* xmin ymin zmin xmax ymax zmax [m] */
    double follow_x;     /* BL_CAM_FOLLOW: wheel position along x [m] */
    double follow_span;  /* BL_CAM_FOLLOW: length of track framed [m] (0 -> 6) */
} bl_camera;

/* Default camera (iso, orthographic). */
void bl_camera_default(bl_camera *c);
/* Preset by name: "iso", "side", "top", "front", "follow", "free"; -1 if unknown. */
int bl_camera_preset(const char *name);

/* A camera resolved for a viewport: basis, eye, projection and viewport in image pixels. */
typedef struct bl_view {
    double eye[3], r[3], u[3], f[3];  /* eye; right, up, forward unit vectors */
    int perspective;
    double hw, hh;       /* ortho: half width/height [m]; perspective: tan of half angles */
    double znear, zfar;  /* clip distances along f [m] */
    int vx, vy, vw, vh;  /* viewport in image pixels (top-left origin) */
} bl_view;

/* Resolve camera c for the viewport (vx, vy, vw, vh): frame = box to fit (usually the
 * deformed bounding box), scene = box of everything drawn (for the clip planes).
 * BL_EINVAL for a degenerate free camera (eye == target, up parallel to the view). */
int bl_camera_resolve(bl_ctx *ctx, const bl_camera *c, const double frame[6],
                      const double scene[6], int vx, int vy, int vw, int vh, bl_view *v);
/* Project world point p to image pixels (*px, *py); returns 0 if behind the eye. */
int bl_view_project(const bl_view *v, const double p[3], double *px, double *py);
/* Column-major 4x4 modelview and projection matrices for OpenGL. */
void bl_view_matrices(const bl_view *v, double modelview[16], double projection[16]);

/* ---- frame options ---------------------------------------------------------------- */

#define BL_RENDER_MAX_ANNOT 8

typedef struct bl_render_opts {
    int width, height;           /* image size [px] */
    int aa;                      /* supersampling factor per axis, 1..4 (0 -> 2) */
    unsigned background;         /* 0xRRGGBB (default white) */
    bl_camera camera;
    const double *disp;          /* 3*nnodes displacement [m] or NULL */
    double scale;                /* displacement magnification */
    const double *field;         /* scalar per node or per cell, or NULL (uniform grey) */
    int field_n;                 /* its length (checked against the scene) */
    int field_loc;               /* BL_LOC_NODE / BL_LOC_CELL */
    int colormap;                /* bl_colormap_find index */
    int fixed_range;             /* 1: use vmin..vmax, 0: the drawn values' min..max */
    double vmin, vmax;
    int edges;                   /* draw face outlines */
    int ghost;                   /* with disp: also draw the undeformed outline (light grey) */
    int lighting;                /* 1 lit (default), 0 flat exact colour-map colours */
    int beams, springs;          /* draw beam / spring lines */
    double beam_width;           /* beam line width in output pixels (0 -> 3) */
    int colorbar;                /* draw the colour bar (when there is a field) */
    int ncat;                    /* > 0: categorical field with values 1..ncat (parts):
                                    Tableau-10 colours and a legend instead of the bar */
    const char *const *cat_names;/* ncat names for the legend (may be NULL) */
    const char *field_label;     /* colour bar caption, e.g. "u_z" */
    const char *units;           /* e.g. "mm" -> caption "u_z [mm]" */
    const char *title;           /* NULL: none */
    int nannot;
    const char *annot[BL_RENDER_MAX_ANNOT];  /* lines shown at the top left */
    int has_marker;              /* wheel-position marker */
    double marker[3];            /* its point [m] (displacement not applied) */
    const char *marker_label;    /* e.g. "wheel" */
    int outlines;                /* part outlines: bold lines along part boundaries and
                                    creases of the solid (bl_scene_noutlines) */
    int triad;                   /* axes triad (x, y, z as seen) at the bottom left */
    int scalebar;                /* scale bar of a nice length (orthographic views) */
    const char *caption;         /* caption line at the bottom; NULL: with disp and
                                    show_scale, "deformation x<scale>" */
    int show_scale;              /* with disp: name the magnification in the caption */
} bl_render_opts;

/* Defaults: 1280 x 720, aa 2, white, iso camera framing the flexible part, viridis,
 * lighting, edges, beams, springs, colour bar; no outlines, triad or scale bar (the Lua
 * binding turns them on), show_scale on. */
void bl_render_opts_default(bl_render_opts *o);

/* Where the overlays of a frame landed (for content checks): rectangles in image pixels
 * {x0, y0, x1, y1} (all -1 when not drawn) and the texts drawn there. */
typedef struct bl_render_info {
    double range[2];             /* colour range used */
    double frame[6];             /* the box the camera framed [m] */
    char caption[192];           /* caption text ("" none) */
    int caption_box[4];
    double caption_at[4];        /* where bl_draw_text drew it: x, y, size, halign */
    char bar_caption[256];       /* colour-bar / legend caption, "label [units]" */
    int bar_box[4];              /* the colour bar's (legend's) region */
    double bar_caption_at[4];    /* x, y, size, halign of its caption */
    int triad_box[4];
    double scalebar_m;           /* scale-bar length [m] (0: none) */
    int scalebar_box[4];
    int viewport[4];             /* the 3D viewport x0, y0, x1, y1 */
} bl_render_info;

/* ---- renderer --------------------------------------------------------------------- */

typedef struct bl_renderer bl_renderer;

/* Create an OSMesa renderer (BL_EUNSUP with the reason if no context can be created). */
int bl_renderer_new(bl_ctx *ctx, bl_renderer **out);
void bl_renderer_free(bl_renderer **r);
/* Render one frame into a new image (*out, free with bl_image_free).  Validates the options
 * (size, field length, finite values, displacement) with messages naming the option.  When
 * view is not NULL it receives the resolved camera (tests, annotations).  When range is not
 * NULL it receives the colour range used. */
int bl_render_frame(bl_renderer *r, const bl_scene *s, const bl_render_opts *o,
                    bl_image **out, bl_view *view, double range[2]);
/* bl_render_frame that also reports where the overlays went (info may be NULL).  Returns
 * BL_EINTR ("interrupted by user during rendering") when the context's interrupt flag is
 * set before or during the frame (polled between stages and in the long loops). */
int bl_render_frame_info(bl_renderer *r, const bl_scene *s, const bl_render_opts *o,
                         bl_image **out, bl_view *view, bl_render_info *info);
/* The caption bl_render_frame draws for these options (o->caption, or the magnification
 * "deformation x300" when o->disp and o->show_scale; "" none). */
void bl_render_caption(const bl_render_opts *o, char *buf, size_t n);
/* The colour range bl_render_frame would use for these options (the drawn field values'
 * min..max, or the fixed range), without rendering; {0, 1} without a field. */
void bl_render_field_range(const bl_scene *s, const bl_render_opts *o, double range[2]);
/* Render and write a PNG (temp name + rename; no partial file on error). */
int bl_render_png(bl_renderer *r, const bl_scene *s, const bl_render_opts *o,
                  const char *path);

/* ---- overlays (overlay.c) ---------------------------------------------------------- */

/* Legend of categories (parts): a colour swatch (Tableau 10, as bl_plot_palette) and the
 * name of each, in the rectangle (x, y, w, h), under the caption. */
void bl_draw_category_legend(bl_image *img, int x, int y, int w, int h, int ncat,
                             const char *const *names, const char *caption, double text_size);
/* Nice tick values covering [lo, hi] (Heckbert, "Nice numbers for graph labels", Graphics
 * Gems, 1990): about `target` ticks at 1, 2 or 5 x 10^k.  Writes at most max values
 * inside [lo, hi] to ticks, returns their count and the step in *step. */
int bl_nice_ticks(double lo, double hi, int target, double *ticks, int max, double *step);
/* Format a tick value with as many decimals as the step needs ("0.25", "1.5e-03"). */
void bl_tick_format(double v, double step, char *buf, int n);
/* Where the colour bar (or the category legend) in the rectangle (x, y, w, h) draws its
 * caption: at[0..3] = x, baseline y, text size, halign for bl_draw_text (valign 0). */
void bl_colorbar_caption_at(int x, int y, int w, const char *caption, double text_size,
                            int legend, double at[4]);
/* Vertical colour bar in the rectangle (x, y, w, h) for bar and labels: gradient of map
 * over [vmin, vmax] (top = vmax), ticks, labels and the caption above it. */
void bl_draw_colorbar(bl_image *img, int x, int y, int w, int h, int map, double vmin,
                      double vmax, const char *caption, double text_size);

#endif
