/*
 * lcsv.h - reading a CSV file of numbers for Lua (private to lua/): what
 * uq.fit takes samples from.
 */
#ifndef LCSV_H
#define LCSV_H

#include <lua.h>

/* Push the columns of the CSV file at path as { name = { values... } },
 * then the array of their names in order, and return how many rows it
 * has: a header line of names, then rows of
 * numbers, separated by commas (blanks around a field ignored, lines of
 * blanks skipped). A missing file, a short or long row or a field that is
 * no number is a raised error "fn: field: ..." naming the line. */
int lbind_read_csv(lua_State *L, const char *path, const char *fn, const char *field);

#endif
