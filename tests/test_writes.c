/*
 * test_writes.c - every file the core writes is written whole or not at
 * all: a run's CSV, a result's moments and its samples replace an existing
 * file completely; when the disk fills up half way (a file size limit, as
 * a full disk would) the old file is intact and no temporary file is left;
 * a device (/dev/full) is written in place, its error reported, and the
 * device left as it was; the replaced file keeps its permissions; a
 * symbolic link is followed, the file it names replaced and the link kept.
 */
#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fixture.h"
#include "mavuq/uq.h"

static char dir[256];

/* path = dir/name */
static const char *in_dir(const char *name)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return path;
}

/* The content of path (up to 63 bytes), "" when absent. */
static const char *content(const char *path)
{
    static char buf[64];
    buf[0] = 0;
    FILE *f = fopen(path, "r");
    if (f) {
        size_t n = fread(buf, 1, sizeof buf - 1, f);
        buf[n] = 0;
        fclose(f);
    }
    return buf;
}

/* The number of files in dir. */
static int files_in_dir(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        n += e->d_name[0] != '.';
    if (d)
        closedir(d);
    return n;
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
}

/* A writer under test: write to path; MQ_OK or an error in err. */
typedef mq_errcode (*writer)(const char *path, mq_error *err);

static mq_run *run;
static mq_result *result;

static mq_errcode write_run(const char *path, mq_error *err)
{
    return mq_run_write_csv(run, path, NULL, 0, 0, err);
}

static mq_errcode write_moments(const char *path, mq_error *err)
{
    return mq_result_write_moments(result, path, NULL, 0, 0, err);
}

static mq_errcode write_samples(const char *path, mq_error *err)
{
    return mq_result_write_samples(result, path, err);
}

/* Over an existing file: replaced whole; under a size limit: refused, the
 * old file intact, nothing left over; to /dev/full: an error, the device
 * still a device. */
static void check_writer(writer w, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s", in_dir(name));
    put(path, "old content\n");
    int before = files_in_dir();
    mq_error err;
    CHECK(w(path, &err) == MQ_OK, "%s: %s", name, err.msg);
    CHECK(strncmp(content(path), "old content", 11) != 0 && strlen(content(path)) > 20,
          "%s: not replaced: '%s'", name, content(path));
    CHECK(files_in_dir() == before, "%s: %d files after writing, %d before", name,
          files_in_dir(), before);

    put(path, "old content\n");
    struct rlimit old, small = { 4096, 4096 };
    getrlimit(RLIMIT_FSIZE, &old);
    small.rlim_max = old.rlim_max;
    setrlimit(RLIMIT_FSIZE, &small);
    mq_errcode rc = w(path, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    CHECK(rc != MQ_OK, "%s: a write past the size limit succeeded", name);
    CHECK_CONTAINS(err.msg, "the file is as it was");
    CHECK(strcmp(content(path), "old content\n") == 0, "%s: the old file became '%s'", name,
          content(path));
    CHECK(files_in_dir() == before, "%s: %d files after a failed write, %d before", name,
          files_in_dir(), before);

    struct stat st;
    if (stat("/dev/full", &st) == 0) {
        CHECK(w("/dev/full", &err) != MQ_OK, "%s: writing /dev/full succeeded", name);
        CHECK_CONTAINS(err.msg, "/dev/full");
        CHECK(stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode), "%s: /dev/full replaced",
              name);
    }
    CHECK(w(in_dir("no/such/dir.csv"), &err) != MQ_OK, "%s: a missing directory", name);
    CHECK_CONTAINS(err.msg, "cannot write");

    /* the old file's permissions are kept */
    put(path, "old content\n");
    chmod(path, 0640);
    CHECK(w(path, &err) == MQ_OK, "%s: %s", name, err.msg);
    CHECK(stat(path, &st) == 0 && (st.st_mode & 07777) == 0640, "%s: mode %o, was 640", name,
          (unsigned)(st.st_mode & 07777));

    /* through a symbolic link: the file it names is replaced, the link stays */
    char target[600], link[600];
    snprintf(target, sizeof target, "%s", in_dir("sub"));
    mkdir(target, 0755);
    snprintf(target, sizeof target, "%s", in_dir("sub/target.csv"));
    snprintf(link, sizeof link, "%s.link", path);
    put(target, "old content\n");
    CHECK(symlink(target, link) == 0, "symlink");
    CHECK(w(link, &err) == MQ_OK, "%s: through a link: %s", name, err.msg);
    struct stat ls;
    CHECK(lstat(link, &ls) == 0 && S_ISLNK(ls.st_mode), "%s: the link was replaced", name);
    CHECK(strncmp(content(target), "old content", 11) != 0 && strlen(content(target)) > 20,
          "%s: the linked file not replaced: '%s'", name, content(target));
    remove(link);
    remove(target);
    rmdir(in_dir("sub"));
    CHECK(files_in_dir() == before, "%s: %d files at the end, %d before", name, files_in_dir(),
          before);
}

int main(void)
{
    signal(SIGXFSZ, SIG_IGN); /* past the limit a write fails with EFBIG instead */
    snprintf(dir, sizeof dir, "%s/mavuq-writes-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR")
                                                                          : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 2;
    }
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *open = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *plant = mq_params_new(&quad->schema), *c = mq_params_new(&open->schema);
    mq_params *s = sim_settings(0.001, 2, 100);
    mq_loop loop = { .plant = quad, .plant_params = plant, .controller = open,
                     .controller_params = c };
    run = run_loop(&loop, s);

    /* a study of 200 samples of a series over 300 times and two scalars,
     * read as Monte Carlo */
    enum { T = 300 };
    mq_germ g = MQ_GERM_NORMAL;
    mq_dist in = { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_MC, &g, 1, 200, 1, &d, &err) == MQ_OK, "%s", err.msg);
    const char *series = "y", *names[2] = { "f", "g" };
    double times[T], y[T + 2];
    for (int k = 0; k < T; k++)
        times[k] = 0.01 * k;
    mq_study_shape shape = { T, times, 1, &series, NULL, 2, names, NULL, &in, NULL, NULL };
    mq_study *study = mq_study_new(&d, &shape, 1e9, &err);
    for (int i = 0; i < 200; i++) {
        for (int k = 0; k < T; k++)
            y[k] = sin(times[k] * (1 + d.xi[i]));
        y[T] = d.xi[i];
        y[T + 1] = d.xi[i] * d.xi[i];
        mq_study_set(study, i, y);
    }
    result = mq_result_new(study, NULL, &err);

    check_writer(write_run, "run.csv");
    check_writer(write_moments, "moments.csv");
    check_writer(write_samples, "samples.csv");

    mq_result_free(result);
    mq_study_free(study);
    mq_design_free(&d);
    mq_run_free(run);
    mq_params_free(plant);
    mq_params_free(c);
    mq_params_free(s);
    mq_registry_free(reg);
    remove(in_dir("run.csv"));
    remove(in_dir("moments.csv"));
    remove(in_dir("samples.csv"));
    rmdir(dir);
    return check_report("test_writes");
}
