/*
 * csv.h - writing CSV fields (private to core/).
 */
#ifndef MQ_CSV_H
#define MQ_CSV_H

#include <stdio.h>

/* Write to f a comma, then as one CSV field the concatenation of the
 * strings that follow (up to a NULL): as it is, or in double quotes with
 * each of its quotes doubled when it holds a comma, a quote, a CR or a LF
 * (RFC 4180). */
void mq_csv_column(FILE *f, ...);

#endif
