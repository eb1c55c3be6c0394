/*
 * atomic_file.c - files written whole or not at all: the bytes go to a
 * temporary file beside the target (same directory, so the same file
 * system), which is flushed to disk and renamed over the target only when
 * everything was written. On any failure the target is as it was and the
 * temporary file is gone. A target that exists and is not a regular file
 * (/dev/stdout, a pipe, /dev/full) is written in place: it cannot be
 * replaced, and renaming over a device would destroy it.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mavuq/mavuq.h"

/* The permissions of a new file under the process's umask. */
static mode_t new_file_mode(void)
{
    mode_t mask = umask(0);
    umask(mask);
    return (mode_t)0666 & ~mask;
}

mq_errcode mq_atomic_open(mq_atomic_file *a, const char *path, mq_error *err)
{
    memset(a, 0, sizeof *a);
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (!(a->f = fopen(path, "w")))
            return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                                strerror(errno));
        a->path = path;
        return MQ_OK;
    }
    size_t len = strlen(path);
    a->temp = malloc(len + 16);
    if (!a->temp)
        return mq_error_set(err, MQ_ERR_NOMEM, "path: out of memory for '%s'", path);
    snprintf(a->temp, len + 16, "%s.tmp-XXXXXX", path);
    int fd = mkstemp(a->temp);
    if (fd < 0) {
        int e = errno;
        free(a->temp);
        a->temp = NULL;
        return mq_error_set(err, MQ_ERR_INVALID, "path: cannot write '%s': %s", path,
                            strerror(e));
    }
    if (fchmod(fd, new_file_mode()) != 0 || !(a->f = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        remove(a->temp);
        free(a->temp);
        a->temp = NULL;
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
    free(a->temp);
    a->temp = NULL;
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
    if (a->temp && rename(a->temp, a->path) != 0)
        return failed(a, errno, err);
    free(a->temp);
    a->temp = NULL;
    return MQ_OK;
}

void mq_atomic_abort(mq_atomic_file *a)
{
    if (a->f)
        fclose(a->f);
    if (a->temp)
        remove(a->temp);
    free(a->temp);
    memset(a, 0, sizeof *a);
}
