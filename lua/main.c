/*
 * main.c -- the `ballast` executable: runs scenario scripts and starts the REPL.
 *
 *   ballast FILE.lua [ARGS]   run a script; global `arg` as in lua (arg[0] = FILE)
 *   ballast -e CHUNK          run a chunk of Lua
 *   ballast -i [FILE]         REPL (after running FILE, if given)
 *   ballast -                 script from standard input
 *   ballast -q ...            quiet: no progress bars
 *   ballast --version | --help
 *   ballast                   REPL on a terminal; otherwise stdin is run as a script
 *
 * The global `ballast` is preloaded (require "ballast" returns it too).  Script errors print
 * "file.lua:LINE: message" and a traceback to stderr; the exit status is then 1.  Ctrl-C
 * stops a running script (core loops poll the interrupt flag; Lua code is stopped by a hook),
 * which then exits with status 130.  When the core saw the Ctrl-C and stopped its computation
 * (the flag consumed), the binding decides: most raise "interrupted by user during <what>";
 * sim:run returns the history so far (h.interrupted = true) and the script goes on (to write
 * it; a second Ctrl-C stops the script).  SIGTERM (a scheduler, kill) is handled the same
 * way, but sticky: every later core computation stops at once too, and the process exits
 * with status 143 (128 + SIGTERM) after the script (or the REPL command) ends, so nothing is
 * left half-written by a kill in the middle of a write (tests/py/test_interrupt.py).
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>

#include "bl_lua.h"
#include "par.h"
#include "runner.h"

#ifndef BL_VERSION
#define BL_VERSION "0.0.0"
#endif

/* Signal handling state of this process (the executable, not core, so a static is fine). */
static lua_State *volatile g_L;
static bl_ctx *volatile g_ctx;
static volatile sig_atomic_t g_interrupted, g_terminated;

static void stop_hook(lua_State *L, lua_Debug *ar)
{
    (void)ar;
    lua_sethook(L, NULL, 0, 0);
    /* the core consumed the interrupt: the binding returned its partial result on purpose
     * (sim:run's history); a SIGTERM stays pending for the next core computation */
    if (g_ctx && !g_ctx->interrupt) {
        if (g_terminated) g_ctx->interrupt = 1;
        return;
    }
    luaL_error(L, g_terminated ? "terminated (SIGTERM)" : "interrupted by user (Ctrl-C)");
}

static void on_sigint(int sig)
{
    if (sig == SIGTERM) g_terminated = 1;
    g_interrupted = 1;
    if (g_ctx) bl_ctx_interrupt(g_ctx);
    if (g_L) lua_sethook(g_L, stop_hook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKCOUNT, 1);
}

static int msghandler(lua_State *L)
{
    const char *msg = lua_tostring(L, 1);
    if (msg == NULL) {
        if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
        msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
    }
    luaL_traceback(L, L, msg, 1);
    return 1;
}

void bl_runner_install_sigint(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
}

int bl_runner_take_interrupt(lua_State *L)
{
    int was = g_interrupted != 0;
    g_interrupted = 0;
    if (was) {
        lua_sethook(L, NULL, 0, 0);
        if (g_ctx) g_ctx->interrupt = 0;
    }
    return was;
}

/* After a SIGTERM: the command or script has ended (its outputs complete or not started);
 * exit with the conventional status of a terminated process. */
static void terminate_now(void)
{
    fprintf(stderr, "ballast: terminated (SIGTERM)\n");
    fflush(NULL);
    exit(128 + SIGTERM);
}

int bl_docall(lua_State *L, int narg, int nres)
{
    int base = lua_gettop(L) - narg;
    lua_pushcfunction(L, msghandler);
    lua_insert(L, base);
    g_L = L;
    struct sigaction sa, old, oldterm;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    sigaction(SIGTERM, &sa, &oldterm);
    int status = lua_pcall(L, narg, nres, base);
    sigaction(SIGINT, &old, NULL);
    sigaction(SIGTERM, &oldterm, NULL);
    lua_sethook(L, NULL, 0, 0);
    g_L = NULL;
    if (g_ctx) g_ctx->interrupt = 0;
    lua_remove(L, base);
    if (status == LUA_OK && g_terminated) terminate_now();
    if (status == LUA_OK) g_interrupted = 0; /* a late Ctrl-C after success is dropped */
    return status;
}

void bl_report(lua_State *L, int status)
{
    if (status == LUA_OK) return;
    const char *msg = lua_tostring(L, -1);
    fprintf(stderr, "%s\n", msg ? msg : "(error without message)");
    fflush(stderr);
    lua_pop(L, 1);
    if (g_terminated) terminate_now();   /* the REPL does not go on after a SIGTERM */
}

static void print_usage(FILE *f, const char *prog)
{
    fprintf(f,
            "usage: %s [options] [script [args]]\n"
            "Run a ballast scenario script, or start the interactive REPL.\n"
            "  -e CHUNK   execute the Lua string CHUNK\n"
            "  -i         enter interactive mode after running the script/chunks\n"
            "  -q         quiet: no progress bars (also BALLAST_QUIET=1)\n"
            "  -          execute standard input (stop handling options)\n"
            "  --         stop handling options\n"
            "  --version  print the version and exit\n"
            "  --help     print this help and exit\n"
            "With no script: the REPL on a terminal, else standard input is run.\n"
            "Scripts see the global `ballast` (also require \"ballast\") and `arg`.\n",
            prog);
}

static int dochunk(lua_State *L, int status)
{
    if (status == LUA_OK) status = bl_docall(L, 0, 0);
    bl_report(L, status);
    return status;
}

/* Build the global `arg`: arg[0] = script, positive = script args, negative = options. */
static void create_arg(lua_State *L, char **argv, int argc, int script)
{
    int narg = argc - (script + 1);
    lua_createtable(L, narg, script + 1);
    for (int i = 0; i < argc; i++) {
        lua_pushstring(L, argv[i]);
        lua_rawseti(L, -2, i - script);
    }
    lua_setglobal(L, "arg");
}

static int run_script(lua_State *L, char **argv, int argc, int script)
{
    const char *fname = argv[script];
    if (strcmp(fname, "-") == 0) fname = NULL;
    int status = luaL_loadfile(L, fname);
    if (status == LUA_OK) {
        int n = argc - script - 1;
        luaL_checkstack(L, n + 3, "too many arguments to script");
        for (int i = script + 1; i < argc; i++) lua_pushstring(L, argv[i]);
        status = bl_docall(L, n, 0);
    }
    bl_report(L, status);
    return status;
}

static int open_ballast(lua_State *L)
{
    luaL_requiref(L, "ballast", luaopen_ballast, 1);
    lua_pop(L, 1);
    g_ctx = bl_lua_ctx(L);
    return 0;
}

static int exit_code(int status)
{
    if (status == LUA_OK) return 0;
    return g_interrupted ? 130 : 1;
}

/* Under mpirun/srun (docs/mpi.md): MPI starts now, so ballast.mpi.rank() is known to the
 * script from its first line; ranks > 0 run quietly (no progress) with their stdout to
 * /dev/null (BALLAST_MPI_OUTPUT=all keeps it): every rank runs the whole script, and one
 * copy of what it prints is enough.  Their stderr (errors) stays. */
static void mpi_start(int *quiet)
{
    if (!bl_par_available() || !bl_par_launched()) return;
    if (bl_par_init(NULL) != BL_OK) {
        fprintf(stderr, "ballast: started by an MPI launcher but MPI_Init failed\n");
        return;
    }
    const char *all = getenv("BALLAST_MPI_OUTPUT");
    if (bl_par_rank() > 0 && !(all && strcmp(all, "all") == 0)) {
        *quiet = 1;
        if (!freopen("/dev/null", "w", stdout))
            fprintf(stderr, "ballast: rank %d: cannot silence stdout\n", bl_par_rank());
    }
}

int main(int argc, char **argv)
{
    const char *prog = argc > 0 ? argv[0] : "ballast";
    int interactive = 0, quiet = 0, script = 0, nchunks = 0;
    int i;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-') break;
        if (strcmp(a, "-") == 0) break;
        if (strcmp(a, "--") == 0) {
            i++;
            break;
        }
        if (strcmp(a, "--version") == 0 || strcmp(a, "-v") == 0) {
            printf("ballast %s (Lua %s.%s)\n", BL_VERSION, LUA_VERSION_MAJOR, LUA_VERSION_MINOR);
            return 0;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            print_usage(stdout, prog);
            return 0;
        }
        if (strcmp(a, "-i") == 0) interactive = 1;
        else if (strcmp(a, "-q") == 0) quiet = 1;
        else if (strcmp(a, "-e") == 0) {
            if (++i >= argc) {
                fprintf(stderr, "%s: '-e' needs an argument\n", prog);
                print_usage(stderr, prog);
                return 2;
            }
            nchunks++;
        } else {
            fprintf(stderr, "%s: unrecognized option '%s'\n", prog, a);
            print_usage(stderr, prog);
            return 2;
        }
    }
    if (i < argc) script = i;
    mpi_start(&quiet);

    lua_State *L = luaL_newstate();
    if (!L) {
        fprintf(stderr, "%s: cannot create Lua state: not enough memory\n", prog);
        return 1;
    }
    luaL_openlibs(L);
    if (quiet) setenv("BALLAST_QUIET", "1", 1);
    lua_pushcfunction(L, open_ballast);
    int status = bl_docall(L, 0, 0);
    if (status != LUA_OK) {
        bl_report(L, status);
        lua_close(L);
        return 1;
    }
    create_arg(L, argv, argc, script ? script : 0);

    /* -e chunks in order */
    for (int k = 1; k < (script ? script : argc) && status == LUA_OK; k++) {
        if (strcmp(argv[k], "-e") == 0) {
            const char *chunk = argv[++k];
            status = dochunk(L, luaL_loadbuffer(L, chunk, strlen(chunk), "=(command line)"));
        }
    }
    if (status == LUA_OK && script) status = run_script(L, argv, argc, script);
    if (status == LUA_OK) {
        if (interactive) bl_repl(L);
        else if (!script && !nchunks) {
            if (isatty(STDIN_FILENO)) bl_repl(L);
            else {
                char *fake[] = {(char *)prog, (char *)"-"};
                status = run_script(L, fake, 2, 1);
            }
        }
    }
    int code = exit_code(status);
    lua_close(L);
    /* a rank that failed alone would leave the others waiting in a collective */
    if (code != 0) bl_par_abort(code);
    return code;   /* MPI, if started, is finalized at exit (par.c registers it) */
}
