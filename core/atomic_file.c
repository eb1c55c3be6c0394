/*
 * atomic_file.c - files written whole or not at all: the bytes go to a
 * temporary file beside the target (same directory, so the same file
 * system), which is flushed to disk and renamed over the target only when
 * everything was written. On any failure the target is as it was and the
 * temporary file is gone.
 *
 * A link is followed to the file it names, dangling or not: that file is
 * replaced (or created) in its own directory and the link stays; a loop of
 * links is refused. A target that exists and is not a regular file
 * (/dev/stdout, a pipe, /dev/full) is written in place: it cannot be
 * replaced, and renaming over a device would destroy it. It is opened
 * without blocking (a pipe no process reads is refused at once, not waited
 * on) and then written as usual. The new file keeps the old one's
 * permissions.
 *
 * A file-size limit (ulimit -f) is an error like a full disk: SIGXFSZ,
 * which would kill the process, is ignored from the first open until the
 * last atomic file is committed or given up (several may be open at once:
 * a plot and its data), then restored; the write fails with EFBIG instead.
 * A program may make every atomic file go nowhere (mq_atomic_discard): what
 * the shell does on the ranks of an MPI job but rank 0, which would
 * otherwise write the same files; libmavuq itself never decides it.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mavuq/mavuq.h"

enum {
    MAX_LINKS = 40,  /* links followed in a row before a loop is assumed, as Linux does */
    LINK_ROOM = 4096 /* the longest text of a link followed, with its end */
};

static pthread_mutex_t hold_lock = PTHREAD_MUTEX_INITIALIZER;
static int holds;                 /* atomic files open */
static struct sigaction held_from; /* SIGXFSZ's disposition before the first */

/* One more atomic file open: SIGXFSZ is ignored while any is. */
static void hold_size_signal(void)
{
    pthread_mutex_lock(&hold_lock);
    if (holds++ == 0) {
        struct sigaction ignore;
        memset(&ignore, 0, sizeof ignore);
        ignore.sa_handler = SIG_IGN;
        sigemptyset(&ignore.sa_mask);
        sigaction(SIGXFSZ, &ignore, &held_from);
    }
    pthread_mutex_unlock(&hold_lock);
}

/* One atomic file fewer: the last restores SIGXFSZ's disposition. */
static void unhold_size_signal(void)
{
    pthread_mutex_lock(&hold_lock);
    if (holds > 0 && --holds == 0)
        sigaction(SIGXFSZ, &held_from, NULL);
    pthread_mutex_unlock(&hold_lock);
}

/* The permissions of a new file under the process's umask. */
static mode_t new_file_mode(void)
{
    mode_t mask = umask(0);
    umask(mask);
    return (mode_t)0666 & ~mask;
}

/* Free what a holds besides its file, and end its hold on SIGXFSZ; it is
 * then closed and empty. */
static void release(mq_atomic_file *a)
{
    free(a->temp);
    free(a->real);
    a->temp = a->real = NULL;
    if (a->path)
        unhold_size_signal();
    a->path = NULL;
}

/* a (its file set) opened for path: MQ_OK. */
static mq_errcode opened(mq_atomic_file *a, const char *path)
{
    a->path = path;
    hold_size_signal();
    return MQ_OK;
}

/* What errno e means for a write: strerror's text, with the cause when the
 * text does not say it. */
static const char *why(int e)
{
    if (e == EFBIG)
        return "File too large (past the limit on file sizes, ulimit -f)";
    if (e == ELOOP)
        return "a loop of symbolic links (or more than 40 in a row)";
    return strerror(e);
}

/* What the non-regular file st is, for messages. */
static const char *kind_of(const struct stat *st)
{
    if (S_ISFIFO(st->st_mode))
        return "a pipe";
    if (S_ISCHR(st->st_mode) || S_ISBLK(st->st_mode))
        return "a device";
    if (S_ISDIR(st->st_mode))
        return "a directory";
    return S_ISSOCK(st->st_mode) ? "a socket" : "not a regular file";
}

/* The error of an open of path (the file it links to: real, or NULL) that
 * failed for reason. */
static mq_errcode cannot_write(const char *path, const char *real, const char *reason,
                               mq_error *err)
{
    return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s'%s%s%s: %s", path,
                        real ? " (a link to '" : "", real ? real : "", real ? "')" : "", reason);
}

/* The name a link to nothing leads to (each link followed from the
 * directory it is in, MAX_LINKS of them at most): a new string, or NULL
 * with errno set. */
static char *follow_dangling(const char *path)
{
    char *p = NULL; /* the name reached; NULL: path itself */
    for (int hops = 0;; hops++) {
        const char *at = p ? p : path;
        struct stat st;
        errno = 0;
        if (lstat(at, &st) != 0 && errno != ENOENT) {
            free(p);
            return NULL;
        }
        if (errno == ENOENT || !S_ISLNK(st.st_mode)) /* the end: to create, or made since */
            return p ? p : strdup(path);
        if (hops == MAX_LINKS) {
            free(p);
            errno = ELOOP;
            return NULL;
        }
        char text[LINK_ROOM];
        ssize_t n = readlink(at, text, sizeof text);
        if (n < 0 || n == (ssize_t)sizeof text) {
            free(p);
            errno = n < 0 ? errno : ENAMETOOLONG;
            return NULL;
        }
        text[n] = '\0';
        const char *slash = strrchr(at, '/');
        size_t dir = text[0] == '/' || !slash ? 0 : (size_t)(slash - at) + 1;
        char *next = malloc(dir + (size_t)n + 1);
        if (next) {
            memcpy(next, at, dir);
            memcpy(next + dir, text, (size_t)n + 1);
        }
        free(p);
        if (!(p = next)) {
            errno = ENOMEM;
            return NULL;
        }
    }
}

/* Open the existing non-regular file path (st) in place, without waiting
 * for a reader of a pipe, then blocking as usual. */
static mq_errcode open_in_place(mq_atomic_file *a, const char *path, const struct stat *st,
                                mq_error *err)
{
    int fd = open(path, O_WRONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0 && errno == ENXIO && S_ISFIFO(st->st_mode))
        return cannot_write(path, NULL, "it is a pipe and no process reads it", err);
    if (fd < 0) {
        char reason[160];
        snprintf(reason, sizeof reason, "%s (%s)", strerror(errno), kind_of(st));
        return cannot_write(path, NULL, reason, err);
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0 ||
        !(a->f = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        return cannot_write(path, NULL, strerror(e), err);
    }
    return opened(a, path);
}

/* Set by mq_atomic_discard: every atomic file goes to /dev/null. */
static int discarding;

void mq_atomic_discard(int discard)
{
    discarding = discard != 0;
}

mq_errcode mq_atomic_open(mq_atomic_file *a, const char *path, mq_error *err)
{
    memset(a, 0, sizeof *a);
    if (discarding) {
        if (!(a->f = fopen("/dev/null", "w")))
            return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                                strerror(errno));
        return opened(a, path);
    }
    struct stat st, link;
    int exists = stat(path, &st) == 0;
    if (!exists && errno != ENOENT)
        return cannot_write(path, NULL, why(errno), err);
    if (exists && !S_ISREG(st.st_mode))
        return open_in_place(a, path, &st, err);
    int is_link = lstat(path, &link) == 0 && S_ISLNK(link.st_mode);
    if (is_link && !(a->real = exists ? realpath(path, NULL) : follow_dangling(path)))
        return mq_error_set(err, MQ_ERR_INVALID, "path: cannot follow the link '%s': %s", path,
                            why(errno));
    const char *target = a->real ? a->real : path;
    size_t len = strlen(target);
    a->temp = malloc(len + 16);
    if (!a->temp) {
        release(a);
        return mq_error_set(err, MQ_ERR_NOMEM, "path: out of memory for '%s'", path);
    }
    snprintf(a->temp, len + 16, "%s.tmp-XXXXXX", target);
    int fd = mkstemp(a->temp);
    if (fd < 0) {
        int e = errno;
        mq_errcode rc = cannot_write(path, a->real, strerror(e), err);
        release(a);
        return rc;
    }
    mode_t mode = exists ? st.st_mode & 07777 : new_file_mode();
    if (fchmod(fd, mode) != 0 || !(a->f = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        remove(a->temp);
        mq_errcode rc = cannot_write(path, a->real, strerror(e), err);
        release(a);
        return rc;
    }
    return opened(a, path);
}

/* The error of a failed write of a (errno e), its temporary file removed. */
static mq_errcode failed(mq_atomic_file *a, int e, mq_error *err)
{
    int replacing = a->temp != NULL;
    mq_error_set(err, MQ_ERR_INVALID, "path: error writing '%s': %s%s", a->path, why(e),
                 replacing ? "; the file is as it was" : "");
    if (a->temp)
        remove(a->temp);
    release(a);
    return MQ_ERR_INVALID;
}

/* Why the stream of a failed when its errno is lost (a write failed
 * before the flush, which had nothing left to write): the error of a
 * block more written at the end of its temporary file (which is to be
 * removed), which meets the same size limit or full disk; EIO otherwise. */
static int lost_error(mq_atomic_file *a)
{
    static const char block[4096];
    int fd = fileno(a->f);
    off_t end = a->temp ? lseek(fd, 0, SEEK_END) : -1;
    return end >= 0 && pwrite(fd, block, sizeof block, end) < 0 ? errno : EIO;
}

mq_errcode mq_atomic_close(mq_atomic_file *a, mq_error *err)
{
    if (!a->f)
        return MQ_OK;
    int e = 0;
    errno = 0;
    if (fflush(a->f) != 0 || ferror(a->f))
        e = errno ? errno : lost_error(a);
    if (!e && a->temp && fsync(fileno(a->f)) != 0)
        e = errno;
    if (fclose(a->f) != 0 && !e)
        e = errno ? errno : EIO;
    a->f = NULL;
    return e ? failed(a, e, err) : MQ_OK;
}

mq_errcode mq_atomic_commit(mq_atomic_file *a, mq_error *err)
{
    if (mq_atomic_close(a, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (a->temp && rename(a->temp, a->real ? a->real : a->path) != 0)
        return failed(a, errno, err);
    release(a);
    return MQ_OK;
}

void mq_atomic_abort(mq_atomic_file *a)
{
    if (a->f)
        fclose(a->f);
    if (a->temp)
        remove(a->temp);
    release(a);
    memset(a, 0, sizeof *a);
}
