/* name.c - the one rule for the names users give to inputs, outputs and
 * parameters, shared by the API that takes them and the loader that reads
 * them back from a file: text a terminal, a CSV header and a plot title
 * show as it is; and the rule for longer text (descriptions, reasons),
 * with the cleaning that makes a model's text pass it. */
#include <stdio.h>
#include <string.h>

#include "message.h"
#include "mavuq/mavuq.h"

/* The length of the UTF-8 sequence at s (1 to 4), or 0 when it is not a
 * valid one: no overlong forms, no surrogates, nothing past U+10FFFF.
 * *code gets its code point. */
static int utf8_sequence(const unsigned char *s, unsigned long *code)
{
    unsigned char c = s[0];
    int len = c < 0x80 ? 1 : c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3
            : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    if (len == 0)
        return 0;
    unsigned long v = len == 1 ? c : (unsigned long)(c & (0x7f >> len));
    for (int i = 1; i < len; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        v = (v << 6) | (s[i] & 0x3fu);
    }
    static const unsigned long least[5] = { 0, 0, 0x80, 0x800, 0x10000 };
    if (v < least[len] || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff))
        return 0;
    *code = v;
    return len;
}

/* MQ_OK when the len bytes of s are UTF-8 without control characters
 * but, when `layout` is set, tabs and newlines; else err naming what. */
static mq_errcode check_characters(const char *what, const unsigned char *s, size_t len,
                                   int layout, mq_error *err)
{
    for (size_t i = 0; i < len;) {
        unsigned long code;
        int n = utf8_sequence(s + i, &code);
        if (n == 0)
            return mq_error_set(err, MQ_ERR_INVALID, "%s: expected UTF-8 text, got an invalid "
                                "byte 0x%02x at byte %zu", what, s[i], i + 1);
        if ((code < 0x20 || (code >= 0x7f && code <= 0x9f)) &&
            !(layout && (code == '\t' || code == '\n')))
            return mq_error_set(err, MQ_ERR_INVALID, "%s: expected text without control "
                                "characters, got U+%04lX at byte %zu", what, code, i + 1);
        i += (size_t)n;
    }
    return MQ_OK;
}

mq_errcode mq_name_check(const char *what, const char *name, size_t max, mq_error *err)
{
    size_t len = name ? strlen(name) : 0;
    if (len == 0 || len > max)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a name of 1 to %zu bytes, got "
                            "%zu", what, max, len);
    return check_characters(what, (const unsigned char *)name, len, 0, err);
}

mq_errcode mq_text_check(const char *what, const char *text, size_t max, mq_error *err)
{
    size_t len = text ? strlen(text) : 0;
    if (len > max)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected at most %zu bytes of text, got "
                            "%zu", what, max, len);
    return check_characters(what, (const unsigned char *)(text ? text : ""), len, 1, err);
}

void mq_text_clean(char *text)
{
    unsigned char *s = (unsigned char *)text;
    for (size_t i = 0; s[i];) {
        unsigned long code;
        int n = utf8_sequence(s + i, &code);
        int control = n > 0 && (code < 0x20 || (code >= 0x7f && code <= 0x9f)) &&
                      code != '\t' && code != '\n';
        if (n == 0 || control) {
            for (int k = 0; k < (n > 0 ? n : 1); k++)
                s[i + (size_t)k] = '?';
            n = n > 0 ? n : 1;
        }
        i += (size_t)n;
    }
}

void mq_text_first_difference(const char *a, const char *b, char *here, char *there,
                              size_t len)
{
    while (*a && *b) {
        size_t na = strcspn(a, "\n"), nb = strcspn(b, "\n");
        if (na != nb || strncmp(a, b, na) != 0)
            break;
        a += na + (a[na] == '\n');
        b += nb + (b[nb] == '\n');
    }
    snprintf(here, len, "%.*s", (int)strcspn(a, "\n"), *a ? a : "(nothing)");
    snprintf(there, len, "%.*s", (int)strcspn(b, "\n"), *b ? b : "(nothing)");
}
