/*
 * plot.h -- line plots of histories to PNG and CSV: several series, legend, axis labels
 * with units, nice ticks, grid, zoomed insets (as in the seed's contact-force figures).
 * Drawn with the 2D layer (image.h) and the embedded font: no system fonts, no display.
 */
#ifndef BL_PLOT_H
#define BL_PLOT_H

#include "ctx.h"
#include "image.h"

typedef struct bl_series {
    const char *label;     /* legend entry (NULL or "" : not in the legend) */
    int n;                 /* number of points */
    const double *x, *y;   /* n values each (borrowed); non-finite points break the line */
    int has_color;         /* 0: next colour of the Tableau-10 palette */
    unsigned color;        /* 0xRRGGBB */
    double width;          /* line width in px at 1000 px image height (0 -> 2) */
    int dashed;            /* 1 dashed line */
    int markers;           /* 1 also draw a dot at each point */
} bl_series;

#define BL_PLOT_MAX_INSETS 4

typedef struct bl_inset {
    double xrange[2];      /* data range shown (x) */
    int has_yrange;        /* 0: fit the data inside xrange */
    double yrange[2];
    double pos[4];         /* x, y, w, h as fractions of the main plot area, from its top left */
} bl_inset;

enum { BL_LEGEND_NONE = 0, BL_LEGEND_UR, BL_LEGEND_UL, BL_LEGEND_LR, BL_LEGEND_LL };

typedef struct bl_plot_opts {
    int width, height;     /* image size [px] (default 1200 x 750) */
    const char *title, *xlabel, *ylabel;   /* labels include their units: "time [s]" */
    int has_xrange, has_yrange;
    double xrange[2], yrange[2];
    int grid;              /* default 1 */
    int legend;            /* BL_LEGEND_* (default upper right) */
    int ninsets;
    bl_inset inset[BL_PLOT_MAX_INSETS];
} bl_plot_opts;

/* Where the main axes landed: data ranges and the pixel rectangle (left, top, right,
 * bottom); data (x, y) maps to px = left + (x - x0)/(x1 - x0) (right - left), likewise y
 * from bottom to top. */
typedef struct bl_plot_axes {
    double x0, x1, y0, y1;
    double left, top, right, bottom;
} bl_plot_axes;

void bl_plot_opts_default(bl_plot_opts *o);
/* The n-th palette colour: Tableau 10 (matplotlib's default cycle "tab10") for 0..9, then
 * the light colours of Tableau 20 for 10..19, repeating after 20. */
unsigned bl_plot_palette(int i);
/* Draw the plot into a new image.  BL_EINVAL naming the series for no data, sizes out of
 * range, bad ranges or insets.  axes (optional) receives the main axes mapping. */
int bl_plot_render(bl_ctx *ctx, const bl_plot_opts *o, const bl_series *s, int ns,
                   bl_image **out, bl_plot_axes *axes);
/* Render and write a PNG (temp name + rename). */
int bl_plot_png(bl_ctx *ctx, const bl_plot_opts *o, const bl_series *s, int ns,
                const char *path);
/* Write the series as CSV (temp name + rename): when all series share the same x values
 * one column per series ("<xlabel>,<label1> [unit],<label2> [unit]...", the unit being the
 * "[...]" at the end of ylabel, appended unless the label names one; an unlabelled series
 * is headed by ylabel), otherwise the long form "series,<xlabel>,<ylabel>".  xlabel and
 * ylabel may be NULL ("x", "y").  BL_EINTR (no file) when interrupted. */
int bl_plot_csv(bl_ctx *ctx, const bl_series *s, int ns, const char *xlabel,
                const char *ylabel, const char *path);

#endif
