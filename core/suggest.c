/* suggest.c - the closest known name to a misspelt one. */
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "mavuq/mavuq.h"
#include "suggest.h"

enum { MAX_WORD = 64 };

/* Edit distance between a and b ignoring case, where a swap of two
 * neighbouring letters counts as one edit (optimal string alignment); words
 * longer than MAX_WORD count as far from everything. */
static int edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > MAX_WORD || lb > MAX_WORD)
        return MAX_WORD;
    int rows[3][MAX_WORD + 1]; /* rows i - 2, i - 1 and i, cyclically */
    for (int j = 0; j <= lb; j++)
        rows[0][j] = j;
    for (int i = 1; i <= la; i++) {
        int *cur = rows[i % 3], *up = rows[(i - 1) % 3], *up2 = rows[(i + 1) % 3];
        cur[0] = i;
        for (int j = 1; j <= lb; j++) {
            int ca = tolower((unsigned char)a[i - 1]), cb = tolower((unsigned char)b[j - 1]);
            int best = up[j - 1] + (ca != cb);
            if (up[j] + 1 < best)
                best = up[j] + 1;
            if (cur[j - 1] + 1 < best)
                best = cur[j - 1] + 1;
            if (i > 1 && j > 1 && ca == tolower((unsigned char)b[j - 2]) &&
                cb == tolower((unsigned char)a[i - 2]) && up2[j - 2] + 1 < best)
                best = up2[j - 2] + 1;
            cur[j] = best;
        }
    }
    return rows[la % 3][lb];
}

int mq_suggest(const char *word, mq_name_at name_at, const void *list, int n)
{
    int best = -1, best_d = MAX_WORD;
    for (int i = 0; i < n; i++) {
        const char *cand = name_at(list, i);
        int d = cand ? edit_distance(word, cand) : MAX_WORD;
        if (d < best_d) {
            best_d = d;
            best = i;
        }
    }
    /* a plausible typo: one edit in a short word, two or three in longer ones */
    int len = (int)strlen(word);
    int limit = len < 4 ? 1 : len < 9 ? 2 : 3;
    return best_d <= limit ? best : -1;
}

void mq_suggest_phrase(char *buf, int len, const char *word, mq_name_at name_at,
                       const void *list, int n)
{
    int i = mq_suggest(word, name_at, list, n);
    if (i >= 0)
        snprintf(buf, (size_t)len, " (did you mean '%s'?)", name_at(list, i));
    else if (len > 0)
        buf[0] = '\0';
}

/* The i-th name of an array of names. */
static const char *array_at(const void *list, int i)
{
    return ((const char *const *)list)[i];
}

int mq_suggest_name(const char *word, const char *const *names, int n)
{
    return mq_suggest(word, array_at, names, n);
}
