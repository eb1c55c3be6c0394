/*
 * atomic_file.c - files written whole or not at all: the bytes go to a
 * temporary file beside the target (same directory, so the same file
 * system), which is flushed to disk and renamed over the target only when
 * everything was written. On any failure the target is as it was and the
 * temporary file is gone. A target that exists and is not a regular file
 * (/dev/stdout, a pipe, /dev/full) is written in place: it cannot be
 * replaced, and renaming over a device would destroy it. A link is
 * followed to the file it names, which is replaced in its own directory;
 * the new file keeps the old one's permissions. In an MPI job the files are
 * rank 0's: the other ranks write to /dev/null.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mavuq/mavuq.h"
#include "mavuq/uq.h"

/* The permissions of a new file under the process's umask. */
static mode_t new_file_mode(void)
{
    mode_t mask = umask(0);
    umask(mask);
    return (mode_t)0666 & ~mask;
}

/* Free what a holds besides its file; it is then closed and empty. */
static void release(mq_atomic_file *a)
{
    free(a->temp);
    free(a->real);
    a->temp = a->real = NULL;
}

mq_errcode mq_atomic_open(mq_atomic_file *a, const char *path, mq_error *err)
{
    memset(a, 0, sizeof *a);
    if (mq_cluster_rank() > 0) { /* rank 0 of an MPI job writes the job's files */
        if (!(a->f = fopen("/dev/null", "w")))
            return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                                strerror(errno));
        a->path = path;
        return MQ_OK;
    }
    struct stat st, link;
    int exists = stat(path, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        if (!(a->f = fopen(path, "w")))
            return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                                strerror(errno));
        a->path = path;
        return MQ_OK;
    }
    if (exists && lstat(path, &link) == 0 && S_ISLNK(link.st_mode) &&
        !(a->real = realpath(path, NULL)))
        return mq_error_set(err, MQ_ERR_INVALID, "path: cannot follow the link '%s': %s", path,
                            strerror(errno));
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
        release(a);
        return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                            strerror(e));
    }
    mode_t mode = exists ? st.st_mode & 07777 : new_file_mode();
    if (fchmod(fd, mode) != 0 || !(a->f = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        remove(a->temp);
        release(a);
        return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                            strerror(e));
    }
    a->path = path;
    return MQ_OK;
}

/* The error of a failed write of a (errno e), its temporary file removed. */
static mq_errcode failed(mq_atomic_file *a, int e, mq_error *err)
{
    int replacing = a->temp != NULL;
    if (a->temp)
        remove(a->temp);
    release(a);
    return mq_error_set(err, MQ_ERR_INVALID, "path: error writing '%s': %s%s", a->path,
                        strerror(e), replacing ? "; the file is as it was" : "");
}

mq_errcode mq_atomic_close(mq_atomic_file *a, mq_error *err)
{
    if (!a->f)
        return MQ_OK;
    int e = 0;
    errno = 0;
    if (fflush(a->f) != 0 || ferror(a->f))
        e = errno ? errno : EIO;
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
