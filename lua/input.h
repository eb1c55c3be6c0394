/*
 * input.h - the lines the mavuq shell's REPL reads (private to lua/): GNU
 * readline at a prompt, Ctrl-C discarding the line, and the history file.
 */
#ifndef INPUT_H
#define INPUT_H

/* Outcomes of reading input, besides the LUA_* status of a compiled chunk. */
enum { READ_EOF = -1, READ_INTR = -2 };

/* Set up readline for read_line: SIGINT is read_line's, and the terminal
 * is restored without the newline readline 8.2 adds after EOF. */
void setup_line_input(void);

/* Find the history file: $MAVUQ_HISTORY, else ~/.mavuq_history; none when
 * stdin is not a terminal, MAVUQ_HISTORY is empty, HOME is unset or the
 * name is too long. Then load it, if it can be read. */
void open_history(void);
/* Keep the last HISTORY_LINES lines of the history file. */
void close_history(void);

/* Read a line with prompt using readline's callback interface, waiting in
 * pselect so that Ctrl-C is seen at once (it discards the line typed so
 * far). Non-empty lines go to the history and its file.
 * Returns LUA_OK with a malloc'd *line, READ_EOF or READ_INTR. */
int read_line(const char *prompt, char **line);

#endif
