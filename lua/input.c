/*
 * input.c - reading the lines of the mavuq shell's REPL with GNU readline.
 * A line is read through readline's callback interface while pselect
 * waits, so that Ctrl-C at the prompt is seen at once: it shows "^C" and
 * discards the line typed so far. The lines typed go to the history, kept
 * in ~/.mavuq_history (or $MAVUQ_HISTORY). TAB is complete.c's.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/select.h>
#include <unistd.h>

#include <readline/readline.h>
#include <readline/history.h>

#include <lua.h>

#include "docall.h"
#include "input.h"

#define HISTORY_NAME ".mavuq_history"   /* in $HOME */
#define HISTORY_LINES 1000

static volatile sig_atomic_t prompt_interrupted = 0;
static char *accepted_line = NULL;        /* set by on_line */
static int line_done = 0;                 /* set by on_line */
static char history_path[4096];           /* "" when there is no history file */

void open_history(void)
{
    const char *env = getenv("MAVUQ_HISTORY"), *home = getenv("HOME");
    int n = -1, tty = isatty(STDIN_FILENO);
    if (tty && env != NULL)
        n = snprintf(history_path, sizeof history_path, "%s", env);
    else if (tty && home != NULL && home[0] != '\0')
        n = snprintf(history_path, sizeof history_path, "%s/%s", home, HISTORY_NAME);
    if (n < 0 || (size_t)n >= sizeof history_path)
        history_path[0] = '\0';
    using_history();
    if (history_path[0] != '\0')
        read_history(history_path);
}

/* Add line to the history and to the end of the history file (writing the
 * whole file when appending fails, as when it does not exist yet). Errors
 * are ignored. */
static void remember_line(const char *line)
{
    add_history(line);
    if (history_path[0] != '\0' && append_history(1, history_path) != 0)
        write_history(history_path);
}

void close_history(void)
{
    if (history_path[0] != '\0')
        history_truncate_file(history_path, HISTORY_LINES);
}

/* SIGINT at the prompt: only note it; read_line discards the line. */
static void on_prompt_sigint(int sig)
{
    (void)sig;
    prompt_interrupted = 1;
}

/* readline's line handler: keep the line (NULL at EOF), stop reading. */
static void on_line(char *line)
{
    accepted_line = line;
    line_done = 1;
    rl_callback_handler_remove();
}

/* Restore the terminal as readline does, minus the newline readline 8.2
 * writes once it has seen EOF (a flag the callback interface never clears);
 * read_line writes its own. */
static void deprep_terminal(void)
{
#if RL_READLINE_VERSION >= 0x0802
    rl_eof_found = 0;
#endif
    rl_deprep_terminal();
}

/* After Ctrl-C at the prompt: show "^C" after the line, reset readline. */
static void abandon_line(void)
{
    rl_point = rl_end;
    rl_redisplay();
    fputs("^C", stdout);
    fflush(stdout);
    rl_free_line_state();
    rl_callback_sigcleanup();
    rl_cleanup_after_signal();
    rl_callback_handler_remove();
}

int read_line(const char *prompt, char **line)
{
    sigset_t block, saved, waitmask;
    int fd, interrupted;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigprocmask(SIG_BLOCK, &block, &saved);
    waitmask = saved;
    sigdelset(&waitmask, SIGINT);
    set_sigint(on_prompt_sigint);
    prompt_interrupted = 0;
    line_done = 0;
    accepted_line = NULL;
    rl_callback_handler_install(prompt, on_line);
    fd = fileno(rl_instream != NULL ? rl_instream : stdin);
    while (!line_done && !prompt_interrupted) {
        fd_set fds;
        int n;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        n = pselect(fd + 1, &fds, NULL, NULL, NULL, &waitmask);
        if (n > 0)
            rl_callback_read_char();
        else if (n < 0 && errno != EINTR)
            break;                             /* unreadable input: EOF */
    }
    interrupted = !line_done && prompt_interrupted;
    if (interrupted)
        abandon_line();
    else if (!line_done)
        rl_callback_handler_remove();
    sigprocmask(SIG_SETMASK, &saved, NULL);    /* a pending ^C hits our flag */
    set_sigint(SIG_DFL);
    if (accepted_line == NULL) {               /* ^C or EOF: end the line */
        fputs("\n", stdout);
        fflush(stdout);
        return interrupted ? READ_INTR : READ_EOF;
    }
    if (accepted_line[0] != '\0')
        remember_line(accepted_line);
    *line = accepted_line;
    return LUA_OK;
}

void setup_line_input(void)
{
    rl_readline_name = "mavuq";
    rl_catch_signals = 0;                      /* read_line handles SIGINT */
    rl_deprep_term_function = deprep_terminal;
}
