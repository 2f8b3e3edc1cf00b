/*
 * repl.c -- the interactive loop of `ballast`.
 *
 * Like lua.c's REPL, plus: GNU readline editing with a persistent history file
 * ($BALLAST_HISTORY, default ~/.ballast_history), tab completion of globals and of the
 * fields/methods of tables and ballast objects (through their metatables' __index table,
 * or mt.__methods for classes whose __index is a function), values
 * printed readably by scripts/pretty.lua (tables, objects through __tostring, API
 * functions by their ballast name), a global help(x) (scripts/help.lua: the API
 * reference of x from docs/api), the lazily loaded library modules (ballast.track ...),
 * multi-line continuation of incomplete chunks, and Ctrl-C handling: at the prompt it
 * discards the line; during a computation it stops it (core loops poll the interrupt
 * flag) and returns to the prompt instead of ending the session.
 *
 * Readline's callback interface is used so that SIGINT can be handled by our own
 * handler (rl_catch_signals = 0) without longjmp.  When stdin is not a terminal the
 * loop reads plain lines (so tests and pipes work without readline).
 */
#include <ctype.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

#include <lauxlib.h>
#include <lua.h>

#include "runner.h"

#define PROMPT "ballast> "
#define PROMPT2 "     >> "
#define HISTORY_MAX 2000
#define LINE_INTERRUPTED ((char *)-1)

static lua_State *g_repl_L;              /* for the completion callback */
static volatile sig_atomic_t g_prompt_sigint;
static char *g_line;
static int g_line_ready;

/* ---- reading lines ----------------------------------------------------------------- */

static void on_prompt_sigint(int sig)
{
    (void)sig;
    g_prompt_sigint = 1;
}

static void line_handler(char *line)
{
    g_line = line;
    g_line_ready = 1;
    rl_callback_handler_remove();
}

/* Between two prompts the terminal is in its own (canonical) mode: readline prepares its
 * mode in rl_callback_handler_install and restores the saved one when a line ends. A
 * Ctrl-D typed in that window -- during a computation, or sent ahead of the prompt -- is
 * taken by the line discipline as an end-of-file marker, which Linux's n_tty keeps in its
 * buffer as a NUL byte; once readline switches to its mode that byte is plain data (C-@),
 * not EOF, and the REPL would wait. So, still in canonical mode: if input is readable but
 * holds no bytes before the next line end (FIONREAD counts none), the next thing waiting is
 * such a marker; a read() then returns 0 and consumes it. New input can only follow it, so
 * the read cannot take a byte of a real line. */
static int pending_tty_eof(void)
{
    struct termios t;
    if (tcgetattr(STDIN_FILENO, &t) != 0 || !(t.c_lflag & ICANON)) return 0;
    struct pollfd pfd = {.fd = STDIN_FILENO, .events = POLLIN};
    if (poll(&pfd, 1, 0) != 1 || !(pfd.revents & POLLIN)) return 0;
    int n = -1;
    if (ioctl(STDIN_FILENO, FIONREAD, &n) != 0 || n != 0) return 0;
    char c;
    return read(STDIN_FILENO, &c, 1) == 0;
}

/* Read one line with readline; NULL on EOF, LINE_INTERRUPTED on Ctrl-C. */
static char *read_tty_line(const char *prompt)
{
    if (pending_tty_eof()) {
        fputs(prompt, rl_outstream); /* as readline shows it before its EOF */
        fflush(rl_outstream);
        return NULL;
    }
    g_line_ready = 0;
    g_line = NULL;
    g_prompt_sigint = 0; /* before the handler is installed: a Ctrl-C from now on counts */
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_prompt_sigint; /* no SA_RESTART: pselect() returns EINTR */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    /* NOFLSH: a Ctrl-C must not make the tty driver discard keys readline has been told
     * are waiting (it would then block in read); they are discarded with the line. */
    struct termios tio, tio_saved;
    int have_tio = tcgetattr(STDIN_FILENO, &tio_saved) == 0;
    if (have_tio) {
        tio = tio_saved;
        tio.c_lflag |= NOFLSH;
        tcsetattr(STDIN_FILENO, TCSANOW, &tio);
    }
    rl_callback_handler_install(prompt, line_handler);
    /* SIGINT stays blocked except inside pselect, so a Ctrl-C that arrives while readline
     * is processing a key is seen at the next loop turn instead of being lost. */
    sigset_t block, orig;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigprocmask(SIG_BLOCK, &block, &orig);
    char *result = NULL;
    if (bl_runner_take_interrupt(g_repl_L)) g_prompt_sigint = 1; /* Ctrl-C just before */
    for (;;) {
        if (g_line_ready) {
            result = g_line;
            break;
        }
        if (g_prompt_sigint) {
            g_prompt_sigint = 0;
            rl_free_line_state();
            rl_callback_sigcleanup();
            rl_replace_line("", 0);
            rl_callback_handler_remove();
            fputs("^C\n", rl_outstream);
            fflush(rl_outstream);
            result = LINE_INTERRUPTED;
            break;
        }
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fileno(rl_instream), &fds);
        int r = pselect(fileno(rl_instream) + 1, &fds, NULL, NULL, NULL, &orig);
        if (r > 0) rl_callback_read_char();
        else if (r < 0 && errno != EINTR) {
            rl_callback_handler_remove();
            break; /* treat as EOF */
        }
    }
    if (have_tio) tcsetattr(STDIN_FILENO, TCSANOW, &tio_saved);
    sigprocmask(SIG_SETMASK, &orig, NULL);
    sigaction(SIGINT, &old, NULL);
    return result;
}

static char *read_plain_line(const char *prompt)
{
    fputs(prompt, stdout);
    fflush(stdout);
    size_t cap = 0;
    char *buf = NULL;
    ssize_t n = getline(&buf, &cap, stdin);
    if (n < 0) {
        free(buf);
        return NULL;
    }
    if (n > 0 && buf[n - 1] == '\n') buf[n - 1] = '\0';
    return buf;
}

/* ---- completion -------------------------------------------------------------------- */

static int is_ident(const char *s)
{
    if (!(isalpha((unsigned char)*s) || *s == '_')) return 0;
    for (; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_')) return 0;
    return 1;
}

/* Replace [obj][key] on top of the stack by obj[key], raw, following metatables' __index
 * tables (no metamethod functions are called while completing). */
static void index_raw(lua_State *L)
{
    int obj = lua_gettop(L) - 1;
    for (int depth = 0; depth < 8; depth++) {
        if (lua_istable(L, obj)) {
            lua_pushvalue(L, obj + 1);
            if (lua_rawget(L, obj) != LUA_TNIL) {
                lua_replace(L, obj);
                lua_settop(L, obj);
                return;
            }
            lua_pop(L, 1);
        }
        if (!lua_getmetatable(L, obj)) break;
        if (lua_getfield(L, -1, "__index") != LUA_TTABLE) break;
        lua_replace(L, obj); /* obj := mt.__index */
        lua_pop(L, 1);       /* drop mt */
    }
    lua_settop(L, obj - 1);
    lua_pushnil(L);
}

/* Push the value named by the chain expr[0..len) ("a.b.c"), or nil. */
static void push_chain(lua_State *L, const char *expr, size_t len)
{
    lua_pushglobaltable(L);
    size_t i = 0;
    while (i < len) {
        size_t j = i;
        while (j < len && expr[j] != '.' && expr[j] != ':') j++;
        lua_pushlstring(L, expr + i, j - i);
        index_raw(L);
        if (lua_isnil(L, -1)) return;
        i = j + 1;
    }
}

static char **g_cands;
static size_t g_ncands, g_capcands;

static void add_cand(const char *prefix, size_t plen, const char *key)
{
    if (g_ncands + 1 >= g_capcands) {
        size_t nc = g_capcands ? 2 * g_capcands : 64;
        char **n = realloc(g_cands, nc * sizeof *n);
        if (!n) return;
        g_cands = n;
        g_capcands = nc;
    }
    size_t kl = strlen(key);
    char *s = malloc(plen + kl + 1);
    if (!s) return;
    memcpy(s, prefix, plen);
    memcpy(s + plen, key, kl + 1);
    for (size_t i = 0; i < g_ncands; i++)
        if (strcmp(g_cands[i], s) == 0) {
            free(s);
            return;
        }
    g_cands[g_ncands++] = s;
}

static void collect_keys(lua_State *L, int idx, const char *prefix, size_t plen,
                         const char *part, int methods_only, int depth)
{
    idx = lua_absindex(L, idx);
    size_t partlen = strlen(part);
    if (lua_istable(L, idx)) {
        lua_pushnil(L);
        while (lua_next(L, idx)) {
            if (lua_type(L, -2) == LUA_TSTRING) {
                const char *k = lua_tostring(L, -2);
                if (strncmp(k, part, partlen) == 0 && is_ident(k) &&
                    (!methods_only || lua_isfunction(L, -1)) && strncmp(k, "__", 2) != 0)
                    add_cand(prefix, plen, k);
            }
            lua_pop(L, 1);
        }
    }
    if (depth < 4 && lua_getmetatable(L, idx)) {
        if (lua_getfield(L, -1, "__index") == LUA_TTABLE)
            collect_keys(L, -1, prefix, plen, part, methods_only, depth + 1);
        lua_pop(L, 1);
        /* classes whose __index is a function keep their methods in mt.__methods */
        if (lua_getfield(L, -1, "__methods") == LUA_TTABLE)
            collect_keys(L, -1, prefix, plen, part, methods_only, depth + 1);
        lua_pop(L, 1);
        /* the ballast table's library modules, loaded on first use (l_ballast.c) */
        if (lua_getfield(L, -1, "__lazy") == LUA_TTABLE && !methods_only) {
            lua_pushnil(L);
            while (lua_next(L, -2)) {
                lua_pop(L, 1);
                if (lua_type(L, -1) == LUA_TSTRING) {
                    const char *k = lua_tostring(L, -1);
                    if (strncmp(k, part, strlen(part)) == 0 && is_ident(k)) add_cand(prefix, plen, k);
                }
            }
        }
        lua_pop(L, 2);
    }
}

static char *cand_generator(const char *text, int state)
{
    static size_t next;
    if (state == 0) {
        for (size_t i = 0; i < g_ncands; i++) free(g_cands[i]);
        g_ncands = 0;
        next = 0;
        lua_State *L = g_repl_L;
        const char *sep = NULL;
        for (const char *p = text; *p; p++)
            if (*p == '.' || *p == ':') sep = p;
        int top = lua_gettop(L);
        if (sep) {
            push_chain(L, text, (size_t)(sep - text));
            if (!lua_isnil(L, -1))
                collect_keys(L, -1, text, (size_t)(sep - text) + 1, sep + 1, *sep == ':', 0);
        } else {
            lua_pushglobaltable(L);
            collect_keys(L, -1, "", 0, text, 0, 0);
            static const char *const kw[] = {"and", "break", "do", "else", "elseif", "end",
                                             "false", "for", "function", "goto", "if", "in",
                                             "local", "nil", "not", "or", "repeat", "return",
                                             "then", "true", "until", "while", NULL};
            for (int k = 0; kw[k]; k++)
                if (strncmp(kw[k], text, strlen(text)) == 0) add_cand("", 0, kw[k]);
        }
        lua_settop(L, top);
    }
    if (next < g_ncands) return strdup(g_cands[next++]);
    return NULL;
}

static char **complete(const char *text, int start, int end)
{
    (void)start;
    (void)end;
    rl_attempted_completion_over = 1; /* no filename completion */
    rl_completion_append_character = '\0';
    return rl_completion_matches(text, cand_generator);
}

/* ---- evaluating ---------------------------------------------------------------------- */

static int incomplete(lua_State *L, int status)
{
    if (status == LUA_ERRSYNTAX) {
        size_t lmsg;
        const char *msg = lua_tolstring(L, -1, &lmsg);
        const char *eof = "<eof>";
        size_t le = strlen(eof);
        if (lmsg >= le && strcmp(msg + lmsg - le, eof) == 0) {
            lua_pop(L, 1);
            return 1;
        }
    }
    return 0;
}

/* Print the values left on the stack from index `base`+1 via ballast.pretty if present. */
static void print_results(lua_State *L, int base)
{
    int n = lua_gettop(L) - base;
    if (n <= 0) return;
    int pretty = 0;
    lua_getglobal(L, "require");
    lua_pushliteral(L, "ballast.pretty");
    if (lua_pcall(L, 1, 1, 0) == LUA_OK && lua_isfunction(L, -1)) pretty = 1;
    else lua_pop(L, 1), lua_pushnil(L);
    int f = lua_gettop(L);
    for (int i = base + 1; i < f; i++) {
        if (i > base + 1) fputs("\t", stdout);
        if (pretty) {
            lua_pushvalue(L, f);
            lua_pushvalue(L, i);
            if (lua_pcall(L, 1, 1, 0) != LUA_OK || !lua_isstring(L, -1)) {
                lua_pop(L, 1);
                luaL_tolstring(L, i, NULL);
            }
        } else {
            luaL_tolstring(L, i, NULL);
        }
        fputs(lua_tostring(L, -1), stdout);
        lua_pop(L, 1);
    }
    fputs("\n", stdout);
    fflush(stdout);
    lua_settop(L, base);
}

static void save_history_file(const char *path)
{
    if (path && *path) {
        stifle_history(HISTORY_MAX);
        write_history(path);
    }
}

/* The global help(x) of the REPL: ballast.help (scripts/help.lua), unless the user has
 * a global of that name. */
static void install_help(lua_State *L)
{
    static const char code[] =
        "if help == nil and type(ballast) == 'table' then\n"
        "  local ok, h = pcall(function() return ballast.help end)\n"
        "  if ok and h then help = h end\n"
        "end\n";
    if (luaL_dostring(L, code) != LUA_OK) lua_pop(L, 1);
}

int bl_repl(lua_State *L)
{
    int tty = isatty(STDIN_FILENO);
    char histpath[4096] = "";
    g_repl_L = L;
    bl_runner_install_sigint();
    install_help(L);
    if (tty) {
        const char *h = getenv("BALLAST_HISTORY");
        const char *home = getenv("HOME");
        if (h) snprintf(histpath, sizeof histpath, "%s", h);
        else if (home) snprintf(histpath, sizeof histpath, "%s/.ballast_history", home);
        rl_readline_name = "ballast";
        rl_catch_signals = 0;
        rl_catch_sigwinch = 1;
        rl_attempted_completion_function = complete;
        rl_basic_word_break_characters = " \t\n\"\\'><=;+-*/%^~#{}()[],&|";
        using_history();
        if (histpath[0]) read_history(histpath);
        lua_getglobal(L, "ballast");
        const char *v = NULL;
        if (lua_istable(L, -1) && lua_getfield(L, -1, "version") == LUA_TSTRING) {
            v = lua_tostring(L, -1);
            printf("ballast %s -- type Lua; help(x) shows the API reference of x; "
                   "ballast.<TAB> completes; Ctrl-D quits\n", v);
            lua_pop(L, 1);
        } else if (lua_istable(L, -1)) lua_pop(L, 1);
        lua_pop(L, 1);
        fflush(stdout);
    }
    char *chunk = NULL;
    size_t chunklen = 0;
    for (;;) {
        const char *prompt = chunk ? PROMPT2 : PROMPT;
        char *line = tty ? read_tty_line(prompt) : read_plain_line(prompt);
        if (line == LINE_INTERRUPTED) {
            free(chunk);
            chunk = NULL;
            chunklen = 0;
            continue;
        }
        if (!line) {
            if (tty) fputs("\n", stdout);
            break;
        }
        size_t ll = strlen(line);
        char *nc = realloc(chunk, chunklen + ll + 2);
        if (!nc) {
            free(line);
            break;
        }
        if (!chunk) nc[0] = '\0';
        chunk = nc;
        if (chunklen) chunk[chunklen++] = '\n';
        memcpy(chunk + chunklen, line, ll + 1);
        chunklen += ll;
        free(line);

        int base = lua_gettop(L);
        /* expression first ("return " .. chunk), then statements */
        const char *src = chunk;
        if (src[0] == '=') src++; /* Lua 5.1 habit: "=x" prints x */
        lua_pushfstring(L, "return %s;", src);
        int status = luaL_loadbuffer(L, lua_tostring(L, -1), lua_rawlen(L, -1), "=stdin");
        lua_remove(L, -2);
        if (status != LUA_OK) {
            lua_pop(L, 1);
            status = luaL_loadbuffer(L, chunk, chunklen, "=stdin");
            if (incomplete(L, status)) continue; /* read more lines */
        }
        if (tty && chunk[0]) {
            add_history(chunk);
        }
        free(chunk);
        chunk = NULL;
        chunklen = 0;
        if (status == LUA_OK) status = bl_docall(L, 0, LUA_MULTRET);
        if (status == LUA_OK) print_results(L, base);
        else {
            bl_report(L, status);
            /* the Ctrl-C that stopped it is spent: not a second one at the next prompt */
            bl_runner_take_interrupt(L);
        }
        lua_settop(L, base);
    }
    free(chunk);
    for (size_t i = 0; i < g_ncands; i++) free(g_cands[i]);
    free(g_cands);
    g_cands = NULL;
    g_ncands = g_capcands = 0;
    if (tty) save_history_file(histpath);
    return 0;
}
