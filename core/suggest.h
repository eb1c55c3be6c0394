/* suggest.h - "did you mean ...?" for unknown names (core-private). */
#ifndef MQ_SUGGEST_H
#define MQ_SUGGEST_H

/* Returns the i-th candidate name of a list, or NULL to skip it. The string
 * need only stay valid until the next call. */
typedef const char *(*mq_name_at)(const void *list, int i);

/* Index of the candidate among n closest to word (case-insensitive edit
 * distance), or -1 when none is close enough to be a plausible typo. */
int mq_suggest(const char *word, mq_name_at name_at, const void *list, int n);

/* Writes " (did you mean 'x'?)" or "" into buf of size len. */
void mq_suggest_phrase(char *buf, int len, const char *word, mq_name_at name_at,
                       const void *list, int n);

#endif
