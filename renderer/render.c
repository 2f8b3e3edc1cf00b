/*
 * render.c -- one frame of a scene with OSMesa (Mesa's off-screen llvmpipe, no display or
 * GPU) and the legacy fixed-function OpenGL pipeline, which OSMesa provides in full.
 *
 * Pipeline: deformed positions p = x + scale u; field -> t in [0,1] over the colour range;
 * per-face normals and feature-angle vertex normals (faces meeting at less than 40 degrees
 * are smoothed, sharper edges of blocks stay crisp); exterior quads drawn with a 1D texture
 * holding the colour map, so colours are interpolated in field value, not in RGB (the
 * colour between two nodes is the map's colour of the interpolated value); two directional
 * lights, two-sided lighting (robust to inverted elements), separate specular so highlights
 * stay white; polygon offset and outlines for the mesh edges; beams and springs as lines.
 * Anti-aliasing by supersampling: the viewport is rendered at aa x the resolution and box
 * filtered down.  Overlays (colour bar, title, annotations, marker, and in a band under the
 * model the axes triad, the scale bar and the caption naming the magnification) are drawn
 * afterwards on the RGB image with the 2D layer (image.c, font.c, overlay.c).  Part
 * outlines are bold lines along the scene's outline edges (scene.c), depth-tested against
 * the faces (which are pushed back by the polygon offset like the mesh edges).  The
 * interrupt flag (Ctrl-C) is polled between the stages and in the long loops.
 */
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "colormap.h"
#include "plot.h"
#include "render.h"
#include "scene_impl.h"

struct bl_renderer {
    bl_ctx *ctx;
    OSMesaContext gl;
    unsigned char *buf;   /* RGBA, bottom-up */
    int bw, bh;
};

void bl_render_opts_default(bl_render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width = 1280;
    o->height = 720;
    o->aa = 2;
    o->background = 0xffffff;
    bl_camera_default(&o->camera);
    o->scale = 1;
    o->field_loc = BL_LOC_NODE;
    o->edges = 1;
    o->lighting = 1;
    o->beams = 1;
    o->springs = 1;
    o->colorbar = 1;
    o->show_scale = 1;
}

void bl_render_caption(const bl_render_opts *o, char *buf, size_t n)
{
    if (o->caption) snprintf(buf, n, "%s", o->caption);
    else if (o->disp && o->show_scale) snprintf(buf, n, "deformation \xc3\x97%.3g", o->scale);
    else if (n) buf[0] = 0;
}

int bl_renderer_new(bl_ctx *ctx, bl_renderer **out)
{
    *out = NULL;
    bl_renderer *r = bl_calloc(ctx, 1, sizeof *r);
    if (!r) return BL_ENOMEM;
    r->ctx = ctx;
    r->gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!r->gl) {
        bl_free(ctx, r);
        return bl_ctx_error(ctx, BL_EUNSUP, "renderer: OSMesa could not create an off-screen "
                            "OpenGL context (is libosmesa6 installed?)");
    }
    *out = r;
    return BL_OK;
}

void bl_renderer_free(bl_renderer **rp)
{
    if (!rp || !*rp) return;
    bl_renderer *r = *rp;
    OSMesaDestroyContext(r->gl);
    bl_free(r->ctx, r->buf);
    bl_free(r->ctx, r);
    *rp = NULL;
}

static int make_current(bl_renderer *r, int w, int h)
{
    if (w != r->bw || h != r->bh || !r->buf) {
        bl_free(r->ctx, r->buf);
        r->buf = bl_malloc(r->ctx, (size_t)4 * (size_t)w * (size_t)h);
        if (!r->buf) return BL_ENOMEM;
        r->bw = w;
        r->bh = h;
    }
    if (!OSMesaMakeCurrent(r->gl, r->buf, GL_UNSIGNED_BYTE, w, h))
        return bl_ctx_error(r->ctx, BL_EUNSUP, "renderer: OSMesaMakeCurrent failed for a %d x %d "
                            "buffer", w, h);
    return BL_OK;
}

/* ---- validation ---------------------------------------------------------------------- */

static int check_opts(bl_ctx *ctx, const bl_scene *s, const bl_render_opts *o)
{
    if (o->width < 16 || o->height < 16 || o->width > 8192 || o->height > 8192)
        return bl_ctx_error(ctx, BL_EINVAL, "render: image size %d x %d: width and height "
                            "must be in 16..8192 pixels", o->width, o->height);
    if (o->ncat < 0 || o->ncat > 256)
        return bl_ctx_error(ctx, BL_EINVAL, "render: %d categories (at most 256)", o->ncat);
    if (o->aa < 0 || o->aa > 4)
        return bl_ctx_error(ctx, BL_EINVAL, "render: aa = %d must be 1..4", o->aa);
    if (o->field) {
        int want = o->field_loc == BL_LOC_CELL ? s->ncells : s->nnodes;
        if (o->field_n != want)
            return bl_ctx_error(ctx, BL_EINVAL, "render: the field has %d values; expected %d "
                                "(one per %s)", o->field_n, want,
                                o->field_loc == BL_LOC_CELL ? "element" : "node");
        for (int i = 0; i < o->field_n; i++)
            if (!isfinite(o->field[i]))
                return bl_ctx_error(ctx, BL_EINVAL, "render: field value %d is %g (not finite)",
                                    i + 1, o->field[i]);
    }
    if (o->disp) {
        if (!isfinite(o->scale))
            return bl_ctx_error(ctx, BL_EINVAL, "render: scale is not finite");
        for (int i = 0; i < 3 * s->nnodes; i++)
            if (!isfinite(o->disp[i]))
                return bl_ctx_error(ctx, BL_EINVAL, "render: displacement of node %d is not "
                                    "finite", i / 3 + 1);
    }
    if (o->fixed_range && !(isfinite(o->vmin) && isfinite(o->vmax) && o->vmax >= o->vmin))
        return bl_ctx_error(ctx, BL_EINVAL, "render: range {%g, %g} must be finite with "
                            "min <= max", o->vmin, o->vmax);
    return BL_OK;
}

/* ---- per-frame data ------------------------------------------------------------------ */

typedef struct frame {
    float *p;       /* 3*nnodes deformed positions */
    float *fn;      /* 3*nfaces face normals */
    float *vert;    /* 4*nfaces*(3+3+1): position, normal, texcoord */
    float *ghost;   /* 4*nfaces*3 undeformed positions (ghost outline) or NULL */
    double lo, hi;  /* colour range */
} frame;

/* Colour range of the values actually drawn (or the fixed one). */
static void field_range(const bl_scene *s, const bl_render_opts *o, double *lo, double *hi)
{
    *lo = 0;
    *hi = 1;
    if (!o->field) return;
    if (o->ncat > 0) {
        *lo = 1;
        *hi = o->ncat;
        return;
    }
    if (o->fixed_range) {
        *lo = o->vmin;
        *hi = o->vmax;
    } else {
        double a = 1e300, b = -1e300;
        if (o->field_loc == BL_LOC_NODE) {
            for (int n = 0; n < s->nnodes; n++)
                if (s->used[n]) a = fmin(a, o->field[n]), b = fmax(b, o->field[n]);
        } else {
            for (int f = 0; f < s->nfaces; f++) {
                int c = s->face_cell[f];
                if (c >= 0 && c < o->field_n) a = fmin(a, o->field[c]), b = fmax(b, o->field[c]);
            }
        }
        if (a > b) a = b = 0;
        *lo = a;
        *hi = b;
    }
    if (*hi - *lo <= 1e-12 * fmax(fabs(*lo), fabs(*hi))) {
        double d = fabs(*lo) > 0 ? 0.01 * fabs(*lo) : 1e-12;
        *lo -= d;
        *hi += d;
    }
}

void bl_render_field_range(const bl_scene *s, const bl_render_opts *o, double range[2])
{
    field_range(s, o, &range[0], &range[1]);
}

static float tex_of(const bl_render_opts *o, const frame *fr, int node, int cell)
{
    if (!o->field) return 0.5f;
    double v;
    if (o->field_loc == BL_LOC_NODE) v = o->field[node];
    else if (cell >= 0 && cell < o->field_n) v = o->field[cell];
    else return 0.5f;
    if (o->ncat > 0) {
        /* category k (1-based) -> centre of texel k-1 of the ncat-texel palette texture */
        int k = (int)lround(v) - 1;
        k = k < 0 ? 0 : k >= o->ncat ? o->ncat - 1 : k;
        return (float)((k + 0.5) / o->ncat);
    }
    double t = (v - fr->lo) / (fr->hi - fr->lo);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    /* map [0,1] onto the texel centres of the 256-entry texture */
    return (float)((0.5 + t * 255.0) / 256.0);
}

static void face_normals(const bl_scene *s, frame *fr)
{
    for (int f = 0; f < s->nfaces; f++) {
        if ((f & 4095) == 4095 && bl_draw_interrupted(s->ctx)) return;
        const int *q = s->face + 4 * f;
        const float *a = fr->p + 3 * q[0], *b = fr->p + 3 * q[1], *c = fr->p + 3 * q[2],
                    *d = fr->p + 3 * q[3];
        /* cross product of the diagonals: the quad's area-weighted normal */
        float d1[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float d2[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
        float n[3] = {d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2],
                      d1[0] * d2[1] - d1[1] * d2[0]};
        float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (l > 0) n[0] /= l, n[1] /= l, n[2] /= l;
        memcpy(fr->fn + 3 * f, n, sizeof n);
    }
}

/* Fill the vertex array: 4 corners per face with the feature-angle normal. */
static void fill_vertices(const bl_scene *s, const bl_render_opts *o, frame *fr)
{
    const float cosf_feat = 0.766f; /* cos 40 deg */
    for (int f = 0; f < s->nfaces; f++) {
        if ((f & 4095) == 4095 && bl_draw_interrupted(s->ctx)) return;
        const float *nf = fr->fn + 3 * f;
        for (int i = 0; i < 4; i++) {
            int node = s->face[4 * f + i];
            float n[3] = {0, 0, 0};
            for (int k = s->adj_start[node]; k < s->adj_start[node + 1]; k++) {
                const float *ng = fr->fn + 3 * s->adj[k];
                if (nf[0] * ng[0] + nf[1] * ng[1] + nf[2] * ng[2] >= cosf_feat)
                    n[0] += ng[0], n[1] += ng[1], n[2] += ng[2];
            }
            float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            if (l > 0) n[0] /= l, n[1] /= l, n[2] /= l;
            else memcpy(n, nf, sizeof n);
            float *v = fr->vert + 7 * (4 * (size_t)f + (size_t)i);
            memcpy(v, fr->p + 3 * node, 3 * sizeof *v);
            memcpy(v + 3, n, 3 * sizeof *v);
            v[6] = tex_of(o, fr, node, s->face_cell[f]);
        }
    }
}

static int frame_prepare(bl_ctx *ctx, const bl_scene *s, const bl_render_opts *o, frame *fr)
{
    memset(fr, 0, sizeof *fr);
    fr->p = bl_malloc(ctx, (size_t)3 * (size_t)s->nnodes * sizeof *fr->p + 1);
    fr->fn = bl_malloc(ctx, (size_t)3 * (size_t)s->nfaces * sizeof *fr->fn + 1);
    fr->vert = bl_malloc(ctx, (size_t)28 * (size_t)s->nfaces * sizeof *fr->vert + 1);
    if (!fr->p || !fr->fn || !fr->vert) return BL_ENOMEM;
    for (int i = 0; i < 3 * s->nnodes; i++)
        fr->p[i] = (float)(s->x[i] + (o->disp ? o->scale * o->disp[i] : 0));
    if (o->ghost && o->disp) {
        fr->ghost = bl_malloc(ctx, (size_t)12 * (size_t)s->nfaces * sizeof *fr->ghost + 1);
        if (!fr->ghost) return BL_ENOMEM;
        for (int i = 0; i < 4 * s->nfaces; i++)
            for (int k = 0; k < 3; k++) fr->ghost[3 * i + k] = (float)s->x[3 * s->face[i] + k];
    }
    field_range(s, o, &fr->lo, &fr->hi);
    face_normals(s, fr);
    fill_vertices(s, o, fr);
    return BL_OK;
}

static void frame_free(bl_ctx *ctx, frame *fr)
{
    bl_free(ctx, fr->p);
    bl_free(ctx, fr->fn);
    bl_free(ctx, fr->vert);
    bl_free(ctx, fr->ghost);
}

/* ---- OpenGL drawing ------------------------------------------------------------------ */

static void gl_setup(const bl_render_opts *o, const bl_view *v)
{
    double mv[16], pr[16];
    bl_view_matrices(v, mv, pr);
    unsigned bg = o->background;
    glClearColor(((bg >> 16) & 255) / 255.f, ((bg >> 8) & 255) / 255.f, (bg & 255) / 255.f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(pr);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    /* lights in eye space: key from the upper left, fill from the lower right */
    GLfloat key[4] = {-0.35f, 0.55f, 0.76f, 0}, fill[4] = {0.5f, -0.3f, 0.8f, 0};
    GLfloat kd[4] = {0.62f, 0.62f, 0.62f, 1}, fd[4] = {0.25f, 0.25f, 0.25f, 1};
    GLfloat amb[4] = {0.30f, 0.30f, 0.30f, 1}, spec[4] = {0.18f, 0.18f, 0.18f, 1};
    GLfloat zero[4] = {0, 0, 0, 1}, white[4] = {1, 1, 1, 1};
    glLightfv(GL_LIGHT0, GL_POSITION, key);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, kd);
    glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
    glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
    glLightfv(GL_LIGHT1, GL_POSITION, fill);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fd);
    glLightfv(GL_LIGHT1, GL_SPECULAR, zero);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, white);
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, white);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, white);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_NORMALIZE);
    glLoadMatrixd(mv);
}

static void gl_colormap_texture(int map, int ncat)
{
    unsigned char tex[256 * 3];
    int n = ncat > 0 ? ncat : 256;
    for (int i = 0; i < n; i++) {
        unsigned c = ncat > 0 ? bl_plot_palette(i) : bl_colormap_rgb(map, i / 255.0);
        tex[3 * i] = (unsigned char)(c >> 16);
        tex[3 * i + 1] = (unsigned char)(c >> 8);
        tex[3 * i + 2] = (unsigned char)c;
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    /* a texture width need not be a power of two since OpenGL 2.0 */
    glTexImage1D(GL_TEXTURE_1D, 0, GL_RGB8, n, 0, GL_RGB, GL_UNSIGNED_BYTE, tex);
    GLint filt = ncat > 0 ? GL_NEAREST : GL_LINEAR;
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, filt);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, filt);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
}

static void gl_faces(const bl_scene *s, const bl_render_opts *o, const frame *fr, int ss)
{
    if (!s->nfaces) return;
    if (o->lighting) glEnable(GL_LIGHTING);
    if (o->field) {
        glEnable(GL_TEXTURE_1D);
        glColor3f(1, 1, 1);
    } else {
        glDisable(GL_TEXTURE_1D);
        GLfloat grey[4] = {0.80f, 0.82f, 0.86f, 1};
        glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, grey);
        glColor4fv(grey);
    }
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glVertexPointer(3, GL_FLOAT, 7 * sizeof(float), fr->vert);
    glNormalPointer(GL_FLOAT, 7 * sizeof(float), fr->vert + 3);
    glTexCoordPointer(1, GL_FLOAT, 7 * sizeof(float), fr->vert + 6);
    glDrawArrays(GL_QUADS, 0, 4 * s->nfaces);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_LIGHTING);
    glDisable(GL_TEXTURE_1D);
    if (o->edges) {
        /* outlines: each quad as a line loop over the same vertex array */
        glLineWidth((GLfloat)ss);
        glColor3f(0.12f, 0.12f, 0.14f);
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        glDrawArrays(GL_QUADS, 0, 4 * s->nfaces);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }
    if (o->ghost && o->disp && fr->ghost) {
        glLineWidth((GLfloat)ss);
        glColor3f(0.62f, 0.62f, 0.66f);
        glVertexPointer(3, GL_FLOAT, 0, fr->ghost);
        /* pushed behind by 0.2 % of the depth range (glDepthRange rather than a polygon
         * offset, whose slope term is ill-defined for faces seen edge-on): where the solid
         * has hardly moved the ghost loses against the surface and the edges, so it shows
         * only where the shape changed */
        glDepthRange(0.002, 1.0);
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        glDrawArrays(GL_QUADS, 0, 4 * s->nfaces);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        glDepthRange(0.0, 1.0);
    }
    glDisableClientState(GL_VERTEX_ARRAY);
}

/* The lines of one kind as GL_LINES (texture coordinates when tex); ground springs get a
 * vertical stub of length stub. */
static void gl_line_list(const bl_lines *L, const frame *fr, int tex, const bl_render_opts *o,
                         double stub)
{
    glBegin(GL_LINES);
    for (int l = 0; l < L->n; l++) {
        int a = L->conn[2 * l], b = L->conn[2 * l + 1];
        const float *pa = fr->p + 3 * a;
        if (tex) glTexCoord1f(tex_of(o, fr, a, L->cell[l]));
        glVertex3fv(pa);
        if (b >= 0) {
            if (tex) glTexCoord1f(tex_of(o, fr, b, L->cell[l]));
            glVertex3fv(fr->p + 3 * b);
        } else {
            glVertex3f(pa[0], pa[1], pa[2] - (float)stub);
        }
    }
    glEnd();
}

static void gl_lines(const bl_scene *s, const bl_render_opts *o, const frame *fr, int ss,
                     double stub)
{
    for (int kind = 0; kind < 2; kind++) {
        const bl_lines *L = &s->lines[kind];
        if (!L->n || (kind == BL_LINE_BEAM && !o->beams) || (kind == BL_LINE_SPRING && !o->springs))
            continue;
        int tex = kind == BL_LINE_BEAM && o->field;
        double w = kind == BL_LINE_BEAM ? (o->beam_width > 0 ? o->beam_width : 3) : 1.5;
        if (tex) {
            /* a dark casing under field-coloured beams, so that they stand out from a
             * surface of the same colour */
            glLineWidth((GLfloat)((w + 2) * ss));
            glColor3f(0.1f, 0.1f, 0.12f);
            gl_line_list(L, fr, 0, o, stub);
        }
        glLineWidth((GLfloat)(w * ss));
        if (tex) {
            glEnable(GL_TEXTURE_1D);
            glColor3f(1, 1, 1);
        } else if (kind == BL_LINE_BEAM) glColor3f(0.2f, 0.2f, 0.25f);
        else glColor3f(0.55f, 0.35f, 0.15f);
        gl_line_list(L, fr, tex, o, stub);
        glDisable(GL_TEXTURE_1D);
    }
}

/* Part outlines: bold dark lines over the faces (which the polygon offset pushed back). */
static void gl_outlines(const int *edges, int n, const frame *fr, int ss)
{
    if (n <= 0) return;
    glLineWidth((GLfloat)(2.5 * ss));
    glColor3f(0.05f, 0.05f, 0.07f);
    glBegin(GL_LINES);
    for (int e = 0; e < n; e++) {
        glVertex3fv(fr->p + 3 * edges[2 * e]);
        glVertex3fv(fr->p + 3 * edges[2 * e + 1]);
    }
    glEnd();
}

/* Box-filter the ss x ss supersampled RGBA buffer (bottom-up) into the image viewport. */
static void downsample(const bl_renderer *r, bl_image *img, const bl_view *v, int ss)
{
    for (int y = 0; y < v->vh && !bl_draw_interrupted(r->ctx); y++)
        for (int x = 0; x < v->vw; x++) {
            unsigned sum[3] = {0, 0, 0};
            for (int j = 0; j < ss; j++) {
                int by = r->bh - 1 - (y * ss + j);
                const unsigned char *p = r->buf + 4 * ((size_t)by * (size_t)r->bw + (size_t)x * ss);
                for (int i = 0; i < ss; i++)
                    for (int k = 0; k < 3; k++) sum[k] += p[4 * i + k];
            }
            int ix = v->vx + x, iy = v->vy + y;
            if (ix < 0 || iy < 0 || ix >= img->w || iy >= img->h) continue;
            unsigned char *q = img->px + 3 * ((size_t)iy * (size_t)img->w + (size_t)ix);
            for (int k = 0; k < 3; k++) q[k] = (unsigned char)((sum[k] + ss * ss / 2) / (ss * ss));
        }
}

/* ---- layout and overlays ------------------------------------------------------------- */

typedef struct layout {
    double ts;                 /* base text size [px] */
    int vx, vy, vw, vh;        /* 3D viewport */
    int cbx, cby, cbw, cbh;    /* colour bar region */
    int by, bh;                /* band under the viewport (triad, scale bar, caption); 0 none */
    char caption[192];
} layout;

static void make_layout(const bl_render_opts *o, layout *L)
{
    int W = o->width, H = o->height;
    L->ts = fmin(fmax(H / 38.0, 10.0), 40.0);
    int top = o->title ? (int)(2.2 * L->ts) : 0;
    int right = o->field && o->colorbar ? (int)fmin(8.5 * L->ts, 0.35 * W) : 0;
    bl_render_caption(o, L->caption, sizeof L->caption);
    int tools = o->triad || o->scalebar;
    L->bh = 0;
    if (H >= 160 && (tools || L->caption[0])) L->bh = (int)((tools ? 4.2 : 1.8) * L->ts);
    L->vx = 0;
    L->vy = top;
    L->vw = W - right;
    L->vh = H - top - L->bh;
    L->by = L->vy + L->vh;
    L->cbx = W - right;
    L->cby = top + (int)(0.5 * L->ts);
    L->cbw = right;
    L->cbh = H - top - (int)(1.5 * L->ts);
}

static void set_box(int b[4], double x0, double y0, double x1, double y1)
{
    b[0] = (int)floor(x0), b[1] = (int)floor(y0), b[2] = (int)ceil(x1), b[3] = (int)ceil(y1);
}

/* Axes triad in the square (x, y, size): the world axes as the camera sees them, x red,
 * y green, z blue, drawn back to front; an axis pointing at the viewer shrinks to a dot. */
static void draw_triad(bl_image *img, const bl_view *v, double x, double y, double size,
                       double ts)
{
    static const unsigned col[3] = {0xd62728, 0x2ca02c, 0x1f77b4};
    static const char *const name[3] = {"x", "y", "z"};
    double cx = x + 0.45 * size, cy = y + 0.55 * size, len = 0.36 * size;
    int order[3] = {0, 1, 2};
    for (int i = 0; i < 3; i++) /* farthest first: largest component along the view */
        for (int j = i + 1; j < 3; j++)
            if (v->f[order[j]] > v->f[order[i]]) {
                int t = order[i];
                order[i] = order[j];
                order[j] = t;
            }
    for (int i = 0; i < 3; i++) {
        int k = order[i];
        double dx = v->r[k] * len, dy = -v->u[k] * len, l = hypot(dx, dy);
        double ex = cx + dx, ey = cy + dy, w = fmax(2, 0.16 * ts);
        bl_draw_line(img, cx, cy, ex, ey, w, col[k]);
        if (l > 0.25 * ts) {
            double ux = dx / l, uy = dy / l, hs = 0.45 * ts;
            double tri[6] = {ex + ux * hs, ey + uy * hs, ex - uy * 0.4 * hs, ey + ux * 0.4 * hs,
                             ex + uy * 0.4 * hs, ey - ux * 0.4 * hs};
            bl_draw_polygon(img, tri, 3, col[k], 1.0);
        }
        double lx = l > 1e-9 ? cx + dx * (1 + 0.9 * ts / l) : cx + 0.6 * ts;
        double ly = l > 1e-9 ? cy + dy * (1 + 0.9 * ts / l) : cy - 0.6 * ts;
        bl_draw_text(img, name[k], lx, ly, ts, 1, 1, 0, col[k]);
    }
}

/* The largest 1, 2 or 5 x 10^k not above x. */
static double nice_floor(double x)
{
    double e = pow(10, floor(log10(x))), f = x / e;
    return (f >= 5 ? 5 : f >= 2 ? 2 : 1) * e;
}

static void length_label(double m, char *buf, size_t n)
{
    if (m >= 0.1) snprintf(buf, n, "%g m", m);
    else if (m >= 1e-4) snprintf(buf, n, "%g mm", m * 1e3);
    else snprintf(buf, n, "%.3g m", m);
}

/* Scale bar at (x, y) (left end of the bar): a nice length of at most maxw pixels in the
 * screen plane of an orthographic view.  Returns its length [m] (0: none drawn). */
static double draw_scalebar(bl_image *img, const bl_view *v, double x, double y, double maxw,
                            double ts, int box[4])
{
    if (v->perspective || v->vw <= 0 || !(v->hw > 0)) return 0;
    double ppm = v->vw / (2 * v->hw); /* pixels per metre */
    double m = nice_floor(maxw / ppm), w = m * ppm;
    unsigned ink = 0x202020;
    double lw = fmax(2, 0.16 * ts);
    bl_draw_line(img, x, y, x + w, y, lw, ink);
    bl_draw_line(img, x, y - 0.35 * ts, x, y + 0.35 * ts, fmax(1, 0.09 * ts), ink);
    bl_draw_line(img, x + w, y - 0.35 * ts, x + w, y + 0.35 * ts, fmax(1, 0.09 * ts), ink);
    char lab[32];
    length_label(m, lab, sizeof lab);
    bl_draw_text(img, lab, x + 0.5 * w, y - 0.6 * ts, 0.9 * ts, 1, 0, 0, ink);
    set_box(box, x - 1, y - 1.4 * ts, x + w + 1, y + 0.4 * ts);
    return m;
}

/* The band under the model: triad, scale bar, caption. */
static void draw_band(bl_image *img, const bl_render_opts *o, const layout *L,
                      const bl_view *v, bl_render_info *info)
{
    if (L->bh <= 0) return;
    double ts = L->ts, x = L->vx + 0.4 * ts, y = L->by;
    if (o->triad) {
        double size = L->bh;
        draw_triad(img, v, x, y, size, ts);
        set_box(info->triad_box, x, y, x + size, y + size);
        x += size + 0.4 * ts;
    }
    if (o->scalebar) {
        double maxw = fmin(9 * ts, 0.3 * L->vw);
        info->scalebar_m = draw_scalebar(img, v, x + 0.3 * ts, y + 0.64 * L->bh, maxw, ts,
                                         info->scalebar_box);
        if (info->scalebar_m > 0) x = info->scalebar_box[2] + 1.2 * ts;
    }
    if (L->caption[0]) {
        double base = y + 0.5 * L->bh + 0.35 * ts;
        double w = bl_draw_text(img, L->caption, x, base, ts, 0, 0, 0, 0x101010);
        snprintf(info->caption, sizeof info->caption, "%s", L->caption);
        info->caption_at[0] = x, info->caption_at[1] = base, info->caption_at[2] = ts;
        info->caption_at[3] = 0;
        set_box(info->caption_box, x - 1, base - 0.8 * ts, x + w + 1, base + 0.3 * ts);
    }
}

static void draw_overlays(bl_image *img, const bl_render_opts *o, const layout *L,
                          const bl_view *v, const frame *fr, bl_render_info *info)
{
    if (o->title)
        bl_draw_text(img, o->title, 0.5 * o->width, 1.45 * L->ts, 1.3 * L->ts, 1, 0, 0, 0x101010);
    for (int i = 0; i < o->nannot && i < BL_RENDER_MAX_ANNOT; i++)
        if (o->annot[i])
            bl_draw_text(img, o->annot[i], L->vx + 0.8 * L->ts, L->vy + (1.6 + 1.4 * i) * L->ts,
                         L->ts, 0, 0, 0, 0x202020);
    if (o->has_marker) {
        double px, py;
        if (bl_view_project(v, o->marker, &px, &py) && px >= v->vx && px < v->vx + v->vw &&
            py >= v->vy && py < v->vy + v->vh) {
            double s = 0.8 * L->ts;
            double tri[6] = {px, py - 0.15 * s, px - 0.55 * s, py - 1.1 * s, px + 0.55 * s,
                             py - 1.1 * s};
            bl_draw_polygon(img, tri, 3, 0xd62728, 1.0);
            if (o->marker_label)
                bl_draw_text(img, o->marker_label, px, py - 1.5 * s, 0.85 * L->ts, 1, 0, 0,
                             0xd62728);
        }
    }
    if (o->field && o->colorbar && L->cbw > 0) {
        char cap[256];
        const char *lab = o->field_label ? o->field_label : "";
        if (o->units && *o->units) snprintf(cap, sizeof cap, "%s [%s]", lab, o->units);
        else snprintf(cap, sizeof cap, "%s", lab);
        if (o->ncat > 0)
            bl_draw_category_legend(img, L->cbx, L->cby, L->cbw, L->cbh, o->ncat, o->cat_names,
                                    cap, L->ts);
        else
            bl_draw_colorbar(img, L->cbx, L->cby, L->cbw, L->cbh, o->colormap, fr->lo, fr->hi,
                             cap, L->ts);
        snprintf(info->bar_caption, sizeof info->bar_caption, "%s", cap);
        bl_colorbar_caption_at(L->cbx, L->cby, L->cbw, cap, L->ts, o->ncat > 0,
                               info->bar_caption_at);
        set_box(info->bar_box, L->cbx, L->cby, L->cbx + L->cbw, L->cby + L->cbh);
    }
    draw_band(img, o, L, v, info);
}

static int draw_gl(bl_renderer *r, const bl_scene *s, const bl_render_opts *o, const frame *fr,
                   const bl_view *v, int ss, double stub)
{
    int st = make_current(r, v->vw * ss, v->vh * ss);
    if (st) return st;
    glViewport(0, 0, v->vw * ss, v->vh * ss);
    gl_setup(o, v);
    if (o->field) gl_colormap_texture(o->colormap, o->ncat);
    gl_faces(s, o, fr, ss);
    gl_lines(s, o, fr, ss, stub);
    if (o->outlines) {
        int *tmp = NULL, n = s->noutl;
        const int *edges = s->outl;
        if (n < 0) {
            st = bl_scene_outline_edges(s, &tmp, &n);
            if (st) return st;
            edges = tmp;
        }
        gl_outlines(edges, n, fr, ss);
        bl_free(r->ctx, tmp);
    }
    glFinish();
    GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        return bl_ctx_error(r->ctx, BL_EUNSUP, "renderer: OpenGL error 0x%x", (unsigned)e);
    return BL_OK;
}

static void info_clear(bl_render_info *info)
{
    memset(info, 0, sizeof *info);
    for (int k = 0; k < 4; k++)
        info->caption_box[k] = info->bar_box[k] = info->triad_box[k] = info->scalebar_box[k] = -1;
}

/* Stage check: 0, or BL_EINTR with the message when the user pressed Ctrl-C. */
static int interrupted(bl_ctx *ctx)
{
    return bl_draw_interrupted(ctx) ? bl_ctx_check_interrupt(ctx, "rendering") : BL_OK;
}

int bl_render_frame_info(bl_renderer *r, const bl_scene *s, const bl_render_opts *o,
                         bl_image **out, bl_view *view, bl_render_info *info_out)
{
    *out = NULL;
    bl_ctx *ctx = r->ctx;
    bl_render_info info;
    info_clear(&info);
    int st = interrupted(ctx);
    if (!st) st = check_opts(ctx, s, o);
    if (st) return st;
    double frame_box[6], scene_box[6];
    st = bl_scene_bbox(s, o->disp, o->scale, -1, scene_box);
    if (st) return st;
    if (o->camera.frame_all) memcpy(frame_box, scene_box, sizeof frame_box);
    else if ((st = bl_scene_bbox_flexible(s, o->disp, o->scale, frame_box))) return st;
    memcpy(info.frame, o->camera.has_box ? o->camera.box : frame_box, sizeof info.frame);
    layout L;
    make_layout(o, &L);
    int ss = o->aa > 0 ? o->aa : 2;
    while (ss > 1 && (L.vw * ss > 8192 || L.vh * ss > 8192)) ss--;
    bl_view v;
    st = bl_camera_resolve(ctx, &o->camera, frame_box, scene_box, L.vx, L.vy, L.vw, L.vh, &v);
    if (st) return st;
    frame fr;
    st = frame_prepare(ctx, s, o, &fr);
    bl_image *img = NULL;
    if (!st) st = interrupted(ctx);
    if (!st) st = bl_image_new(ctx, o->width, o->height, o->background, &img);
    double diag = sqrt(pow(scene_box[3] - scene_box[0], 2) + pow(scene_box[4] - scene_box[1], 2) +
                       pow(scene_box[5] - scene_box[2], 2));
    if (!st) st = draw_gl(r, s, o, &fr, &v, ss, 0.03 * diag);
    if (!st) st = interrupted(ctx);
    if (!st) {
        downsample(r, img, &v, ss);
        draw_overlays(img, o, &L, &v, &fr, &info);
        st = interrupted(ctx);
    }
    if (!st) {
        if (view) *view = v;
        info.range[0] = fr.lo, info.range[1] = fr.hi;
        set_box(info.viewport, L.vx, L.vy, L.vx + L.vw, L.vy + L.vh);
        if (info_out) *info_out = info;
        *out = img;
    } else {
        bl_image_free(&img);
    }
    frame_free(ctx, &fr);
    return st;
}

int bl_render_frame(bl_renderer *r, const bl_scene *s, const bl_render_opts *o,
                    bl_image **out, bl_view *view, double range[2])
{
    bl_render_info info;
    int st = bl_render_frame_info(r, s, o, out, view, &info);
    if (!st && range) range[0] = info.range[0], range[1] = info.range[1];
    return st;
}

int bl_render_png(bl_renderer *r, const bl_scene *s, const bl_render_opts *o, const char *path)
{
    bl_image *img = NULL;
    int st = bl_render_frame(r, s, o, &img, NULL, NULL);
    if (st) return st;
    st = bl_png_write(r->ctx, img, path);
    bl_image_free(&img);
    return st;
}
