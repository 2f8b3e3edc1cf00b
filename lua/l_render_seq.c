/*
 * l_render_seq.c -- Lua binding of frame sequences: ballast.render_sequence
 * (docs/api/render.md).  Each frame is read with the frame reader of l_render.c over the
 * outer table's defaults; a first pass finds the union of the frames' colour ranges; the
 * frames are written as numbered PNGs (into a temporary directory when an animation is
 * encoded with ffmpeg) under lua_pcall, so an error or Ctrl-C in a frame removes the
 * temporary frames before it propagates.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "l_render.h"
#include "model.h"
#include "progress.h"


static const char *const seq_keys[] = {"model", "out", "frames", "count", "fps", "ffmpeg",
                                       FRAME_KEYS, NULL};
static const char *const frame_keys[] = {FRAME_KEYS, NULL};

/* Push the options of frame i (1-based): the outer table's frame keys overlaid with the
 * frame's own table (frames[i] or frames(i)). */
static void push_frame_table(lua_State *L, int opt, lua_Integer i, const char *fn)
{
    lua_newtable(L);
    int t = lua_gettop(L);
    for (int k = 0; frame_keys[k]; k++) {
        lua_getfield(L, opt, frame_keys[k]);
        lua_setfield(L, t, frame_keys[k]);
    }
    lua_getfield(L, opt, "model"); /* for bl_lr_prepare's check that a frames function kept it */
    lua_setfield(L, t, "model");
    if (lua_getfield(L, opt, "frames") == LUA_TFUNCTION) {
        lua_pushinteger(L, i);
        lua_call(L, 1, 1);
    } else {
        lua_geti(L, -1, i);
        lua_remove(L, -2);
    }
    if (!lua_istable(L, -1))
        luaL_error(L, "%s: field 'frames'[%d] must be a table of frame options, got %s", fn, (int)i,
                   luaL_typename(L, -1));
    char what[64];
    snprintf(what, sizeof what, "%s frame %d", fn, (int)i);
    bl_lua_checkopts(L, -1, what, frame_keys);
    lua_pushnil(L);
    while (lua_next(L, -2)) {
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_settable(L, t);
    }
    lua_pop(L, 1);
}

static int find_ffmpeg(void)
{
    const char *path = getenv("PATH");
    if (!path) return 0;
    char buf[4096];
    while (*path) {
        size_t n = strcspn(path, ":");
        snprintf(buf, sizeof buf, "%.*s/ffmpeg", (int)n, path);
        if (n && access(buf, X_OK) == 0) return 1;
        path += n + (path[n] == ':');
    }
    return 0;
}

static int is_video(const char *out)
{
    const char *dot = strrchr(out, '.');
    static const char *const ext[] = {".mp4", ".webm", ".gif", ".mkv", ".avi", NULL};
    for (int i = 0; dot && ext[i]; i++)
        if (strcmp(dot, ext[i]) == 0) return 1;
    return 0;
}

/* Run ffmpeg on the numbered PNG frames; returns 0 on success. */
static int run_ffmpeg(const char *prog, const char *pattern, double fps, const char *dest)
{
    char rate[32];
    snprintf(rate, sizeof rate, "%g", fps);
    int gif = strlen(dest) > 4 && strcmp(dest + strlen(dest) - 4, ".gif") == 0;
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        if (gif)
            execlp(prog, "ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i",
                   pattern, dest, (char *)NULL);
        else
            execlp(prog, "ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i",
                   pattern, "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                   dest, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

typedef struct seqout {
    char stem[1024];   /* frames: <stem>_%04d.png */
    char video[1024];  /* final animation path or "" */
    char tmpdir[1024]; /* frames directory when encoding */
    int encode;
} seqout;

static void seq_paths(lua_State *L, const char *fn, const char *out, const char *prog,
                      seqout *so)
{
    memset(so, 0, sizeof *so);
    const char *dot = strrchr(out, '.');
    size_t stem = dot ? (size_t)(dot - out) : strlen(out);
    if (is_video(out)) {
        snprintf(so->video, sizeof so->video, "%.1000s", out);
        if (prog && (strchr(prog, '/') ? access(prog, X_OK) == 0 : find_ffmpeg())) {
            so->encode = 1;
            snprintf(so->tmpdir, sizeof so->tmpdir, "%.990s.frames-%ld", out, (long)getpid());
            if (mkdir(so->tmpdir, 0755) != 0)
                luaL_error(L, "%s: cannot create the frame directory '%s'", fn, so->tmpdir);
            snprintf(so->stem, sizeof so->stem, "%.1000s/frame", so->tmpdir);
            return;
        }
    } else if (!dot || strcmp(dot, ".png") != 0) {
        luaL_error(L, "%s: out = '%s' must end in .png (numbered frames) or .mp4, .webm, .gif, "
                   ".mkv, .avi (an animation)", fn, bl_lua_safe(L, out));
    }
    snprintf(so->stem, sizeof so->stem, "%.*s", (int)(stem < 1000 ? stem : 1000), out);
}

static void frame_path(const seqout *so, lua_Integer i, char *buf, size_t n)
{
    snprintf(buf, n, "%s_%04d.png", so->stem, (int)i);
}

static void remove_frames(const seqout *so, lua_Integer upto)
{
    char p[2200];
    for (lua_Integer i = 1; i <= upto; i++) {
        frame_path(so, i, p, sizeof p);
        remove(p);
    }
    if (so->tmpdir[0]) rmdir(so->tmpdir);
}

/* First pass: the union of the frames' colour ranges. */
static void sequence_range(lua_State *L, const char *fn, const bl_model *m, const bl_scene *s,
                           lua_Integer count, double range[2], int *has_field)
{
    range[0] = 1e300;
    range[1] = -1e300;
    *has_field = 0;
    for (lua_Integer i = 1; i <= count; i++) {
        int top = lua_gettop(L);
        push_frame_table(L, 1, i, fn);
        bl_lr_prep P;
        bl_lr_prepare(L, lua_gettop(L), fn, m, s, &P);
        if (P.o.field) {
            double r[2];
            bl_render_field_range(s, &P.o, r);
            range[0] = fmin(range[0], r[0]);
            range[1] = fmax(range[1], r[1]);
            *has_field = 1;
        }
        lua_settop(L, top);
    }
    if (bl_lua_optboolean_field(L, 1, fn, "symmetric", 0)) {
        double a = fmax(fabs(range[0]), fabs(range[1]));
        range[0] = -a;
        range[1] = a;
    }
}

static lua_Integer sequence_count(lua_State *L, const char *fn)
{
    int t = lua_getfield(L, 1, "frames");
    lua_Integer count = 0;
    if (t == LUA_TTABLE) count = luaL_len(L, -1);
    else if (t == LUA_TFUNCTION) count = bl_lua_optinteger_field(L, 1, fn, "count", 0);
    else luaL_error(L, "%s: frames = must be a list of frame tables or a function(i)", fn);
    lua_pop(L, 1);
    if (count < 1) luaL_error(L, "%s: no frames (frames is empty or count < 1)", fn);
    return count;
}

/* Render every frame to its PNG, with a progress bar; returns the frame paths table. */
typedef struct seqjob {
    const char *fn;
    const bl_model *m;
    bl_scene *s;
    lua_Integer count;
    const double *range;
    int fixed;
    const seqout *so;
} seqjob;

static void render_frames(lua_State *L, int opt, const seqjob *j)
{
    const char *fn = j->fn;
    const bl_model *m = j->m;
    bl_scene *s = j->s;
    lua_Integer count = j->count;
    const double *range = j->range;
    int fixed = j->fixed;
    const seqout *so = j->so;
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_renderer *r = bl_lr_renderer(L, fn);
    lua_createtable(L, (int)count, 0);
    int paths = lua_gettop(L);
    bl_progress pr;
    bl_progress_begin(&pr, ctx, NULL, "render frames", (double)count, "frames");
    for (lua_Integer i = 1; i <= count; i++) {
        int top = lua_gettop(L);
        push_frame_table(L, opt, i, fn);
        bl_lr_prep P;
        bl_lr_prepare(L, lua_gettop(L), fn, m, s, &P);
        if (fixed && P.o.field && !P.o.fixed_range) {
            P.o.fixed_range = 1;
            P.o.vmin = range[0];
            P.o.vmax = range[1];
        }
        char path[2200];
        frame_path(so, i, path, sizeof path);
        int st = P.o.outlines ? bl_scene_build_outlines(s) : BL_OK; /* once, kept */
        if (!st) st = bl_render_png(r, s, &P.o, path);
        if (!st) st = bl_progress_update(&pr, (double)i);
        if (st) {
            bl_progress_end(&pr);
            if (so->encode) remove_frames(so, i);
            bl_ctx_wrap(ctx, "frame %d: ", (int)i);
            bl_lua_fail(L, fn);
        }
        lua_settop(L, top);
        lua_pushstring(L, path);
        lua_rawseti(L, paths, i);
    }
    bl_progress_end(&pr);
}

/* ffmpeg option: true (default) = the one on PATH if any, false = PNG frames (NULL),
 * "path" = that encoder (must be executable). */
static const char *read_encoder(lua_State *L, const char *fn)
{
    const char *prog = "ffmpeg";
    int ft = lua_getfield(L, 1, "ffmpeg");
    if (ft == LUA_TSTRING) {
        prog = lua_tostring(L, -1);
        if (access(prog, X_OK) != 0)
            luaL_error(L, "%s: ffmpeg = '%s' is not an executable file", fn, bl_lua_safe(L, prog));
    } else if (ft == LUA_TBOOLEAN) {
        if (!lua_toboolean(L, -1)) prog = NULL;
    } else if (ft != LUA_TNIL) {
        luaL_error(L, "%s: ffmpeg must be a boolean or the encoder's path, got %s", fn,
                   luaL_typename(L, -1));
    }
    lua_pop(L, 1); /* a string stays referenced by the options table */
    return prog;
}

/* render_frames under lua_pcall: (job, options) -> frame paths */
static int render_frames_protected(lua_State *L)
{
    const seqjob *j = lua_touserdata(L, 1);
    render_frames(L, 2, j);
    return 1;
}

/* ballast.render_sequence{model=, frames=, out=, ...} -> {frames=, animation=, range=} */
int bl_lr_render_sequence(lua_State *L)
{
    const char *fn = "ballast.render_sequence";
    bl_lua_checkopts(L, 1, fn, seq_keys);
    const char *out = bl_lua_optstring_field(L, 1, fn, "out", NULL);
    if (!out || !*out) luaL_error(L, "%s: out = \"name.png\" or \"name.mp4\" is required", fn);
    double fps = bl_lua_optnumber_field(L, 1, fn, "fps", 25);
    if (!(fps > 0 && fps <= 240)) bl_lr_errorf(L, "%s: fps = %g must be in (0, 240]", fn, fps);
    const char *prog = read_encoder(L, fn);
    lua_Integer count = sequence_count(L, fn);
    bl_model *m;
    bl_scene *s = bl_lr_model_scene(L, 1, fn, &m);
    double range[2] = {0, 1};
    int has_field = 0, fixed = lua_getfield(L, 1, "range") == LUA_TNIL;
    if (!fixed) bl_lr_read_vec(L, -1, fn, "range", 2, range);   /* reported as given */
    lua_pop(L, 1);
    if (fixed) sequence_range(L, fn, m, s, count, range, &has_field);
    fixed = fixed && has_field;
    seqout so;
    seq_paths(L, fn, out, prog, &so);
    /* frames under pcall, so that an error in a frame (a bad field, a failing frames(i))
     * removes the temporary frame directory of an animation before it propagates */
    seqjob job = {fn, m, s, count, range, fixed, &so};
    lua_pushcfunction(L, render_frames_protected);
    lua_pushlightuserdata(L, &job);
    lua_pushvalue(L, 1);
    if (lua_pcall(L, 2, 1, 0) != LUA_OK) {
        if (so.encode) remove_frames(&so, count);
        return lua_error(L);
    }
    int paths = lua_gettop(L);
    lua_createtable(L, 0, 4);
    if (so.encode) {
        char tmp[2300], pattern[2200];
        const char *dot = strrchr(so.video, '.');
        snprintf(tmp, sizeof tmp, "%s.tmp-%ld%s", so.video, (long)getpid(), dot);
        snprintf(pattern, sizeof pattern, "%s_%%04d.png", so.stem);
        int ok = run_ffmpeg(prog, pattern, fps, tmp) == 0 && rename(tmp, so.video) == 0;
        remove(tmp);
        remove_frames(&so, count);
        if (!ok) luaL_error(L, "%s: ffmpeg failed to encode '%s'", fn, so.video);
        lua_pushstring(L, so.video);
        lua_setfield(L, -2, "animation");
    } else {
        if (so.video[0] && !bl_lua_ctx(L)->quiet)
            fprintf(stderr, "%s: ffmpeg not found on PATH; wrote %d PNG frames %s_NNNN.png "
                    "instead of '%s'\n", fn, (int)count, so.stem, so.video);
        lua_pushvalue(L, paths);
        lua_setfield(L, -2, "frames");
    }
    bl_lr_push_range(L, range);
    lua_setfield(L, -2, "range");
    lua_pushinteger(L, count);
    lua_setfield(L, -2, "count");
    return 1;
}

