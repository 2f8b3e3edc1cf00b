/*
 * progress.c -- progress bar / stage lines on stderr (see progress.h).
 *
 * ETA is the linear extrapolation elapsed * (total - done) / done, which is what users
 * expect from a bar; the rate is done / elapsed.  Labels are padded to 24 columns so the
 * bars of successive stages line up, never cut ("modal: Sturm count (MUMPS)" stays whole).
 */
#include "progress.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

#define BAR_WIDTH 30

void bl_progress_format_time(double s, char *buf, size_t n)
{
    if (!(s >= 0) || s > 359999) {
        snprintf(buf, n, "--:--");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, n, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    else
        snprintf(buf, n, "%ld:%02ld", t / 60, t % 60);
}

void bl_progress_begin(bl_progress *p, bl_ctx *ctx, FILE *out, const char *label, double total,
                       const char *unit)
{
    memset(p, 0, sizeof *p);
    p->ctx = ctx;
    p->out = out ? out : stderr;
    snprintf(p->label, sizeof p->label, "%s", label ? label : "working");
    snprintf(p->unit, sizeof p->unit, "%s", unit ? unit : "it");
    p->total = total;
    p->t0 = p->tlast = bl_time_now();
    p->active = !(ctx && ctx->quiet);
    int mode = ctx ? ctx->progress_tty : -1;
    p->tty = mode < 0 ? isatty(fileno(p->out)) : mode;
    if (p->active && !p->tty) {
        if (total > 0)
            fprintf(p->out, "%s: started (%.0f %s)\n", p->label, total, p->unit);
        else
            fprintf(p->out, "%s: started\n", p->label);
        fflush(p->out);
    }
}

static void draw(bl_progress *p, double now)
{
    double el = now - p->t0;
    double rate = el > 0 ? p->done / el : 0;
    char eta[16], elapsed[16];
    bl_progress_format_time(el, elapsed, sizeof elapsed);
    if (p->total > 0) {
        double f = p->done / p->total;
        if (f > 1) f = 1;
        if (f < 0) f = 0;
        int fill = (int)floor(f * BAR_WIDTH + 0.5);
        char bar[BAR_WIDTH + 1];
        for (int i = 0; i < BAR_WIDTH; i++) bar[i] = i < fill ? '#' : '.';
        bar[BAR_WIDTH] = '\0';
        bl_progress_format_time(p->done > 0 ? el * (p->total - p->done) / p->done : -1, eta,
                                sizeof eta);
        fprintf(p->out, "\r%-24s [%s] %3.0f%%  %9.3g %s/s  ETA %s ", p->label, bar, 100 * f,
                rate, p->unit, eta);
    } else {
        fprintf(p->out, "\r%-24s %10.0f %s  %9.3g %s/s  %s ", p->label, p->done, p->unit, rate,
                p->unit, elapsed);
    }
    fflush(p->out);
}

int bl_progress_update(bl_progress *p, double done)
{
    p->done = done;
    if (p->ctx && p->ctx->interrupt) return bl_ctx_check_interrupt(p->ctx, p->label);
    if (!p->active || !p->tty) return BL_OK;
    double now = bl_time_now();
    if (now - p->tlast < 0.1) return BL_OK;
    p->tlast = now;
    draw(p, now);
    return BL_OK;
}

void bl_progress_end(bl_progress *p)
{
    if (!p->active) return;
    double now = bl_time_now();
    if (p->tty) {
        if (p->total > 0 && !(p->ctx && p->ctx->status == BL_EINTR)) p->done = p->total;
        draw(p, now);
        fprintf(p->out, "\n");
    } else {
        if (p->done > 0)
            fprintf(p->out, "%s: done in %.3g s (%.0f %s)\n", p->label, now - p->t0, p->done,
                    p->unit);
        else
            fprintf(p->out, "%s: done in %.3g s\n", p->label, now - p->t0);
    }
    fflush(p->out);
    p->active = 0;
}
