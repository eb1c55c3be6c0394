/*
 * test_writes.c - every file the core writes is written whole or not at
 * all: a run's CSV, a result's moments and its samples replace an existing
 * file completely; past a file size limit (SIGXFSZ left at its default,
 * which kills) the write is an error, the old file intact and no temporary
 * file left; a device (/dev/full) is written in place, its error reported,
 * and the device left as it was; the replaced file keeps its permissions;
 * a symbolic link is followed, the file it names replaced and the link
 * kept, a link to nothing (through another, relative ones) creates the
 * file it names and stays a link, a loop of links is refused; a pipe no
 * process reads is refused at once. SIGXFSZ is ignored while atomic files
 * are open, two at once included, and its handler restored after. Names
 * with quotes, commas and newlines make a samples CSV whose header an RFC
 * 4180 reader splits into those names.
 */
#include <dirent.h>
#include <errno.h>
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
    CHECK_CONTAINS(err.msg, "File too large (past the limit on file sizes, ulimit -f)");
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

    /* through a link to a link to nothing, both relative: the file at the
     * end is created and both stay links */
    char first[600];
    snprintf(first, sizeof first, "%s.first", path);
    snprintf(link, sizeof link, "%s.dangling", path);
    CHECK(symlink("sub/created.csv", first) == 0, "symlink");
    CHECK(symlink(strrchr(first, '/') + 1, link) == 0, "symlink");
    CHECK(w(link, &err) == MQ_OK, "%s: through a dangling link: %s", name, err.msg);
    CHECK(lstat(link, &ls) == 0 && S_ISLNK(ls.st_mode), "%s: the link was replaced", name);
    CHECK(lstat(first, &ls) == 0 && S_ISLNK(ls.st_mode), "%s: the first link was replaced",
          name);
    CHECK(lstat(in_dir("sub/created.csv"), &ls) == 0 && S_ISREG(ls.st_mode) &&
              strlen(content(in_dir("sub/created.csv"))) > 20,
          "%s: the file the links name was not created", name);
    remove(link);
    remove(first);
    remove(in_dir("sub/created.csv"));
    rmdir(in_dir("sub"));

    /* a loop of links: refused, nothing made */
    snprintf(first, sizeof first, "%s.loop1", path);
    snprintf(link, sizeof link, "%s.loop2", path);
    CHECK(symlink(link, first) == 0 && symlink(first, link) == 0, "symlink");
    CHECK(w(first, &err) != MQ_OK, "%s: a loop of links accepted", name);
    CHECK_CONTAINS(err.msg, "a loop of symbolic links");
    CHECK_CONTAINS(err.msg, first);
    remove(link);
    remove(first);

    /* a pipe without a reader: refused at once (alarm's default action
     * ends the test if the open waits) */
    snprintf(first, sizeof first, "%s.pipe", path);
    CHECK(mkfifo(first, 0644) == 0, "mkfifo: %s", strerror(errno));
    alarm(20);
    CHECK(w(first, &err) != MQ_OK, "%s: a pipe without a reader accepted", name);
    alarm(0);
    CHECK_CONTAINS(err.msg, first);
    CHECK_CONTAINS(err.msg, "a pipe and no process reads it");
    remove(first);
    CHECK(files_in_dir() == before, "%s: %d files at the end, %d before", name, files_in_dir(),
          before);
}

static volatile sig_atomic_t size_signals;
static void on_size_signal(int sig)
{
    (void)sig;
    size_signals++;
}

/* SIGXFSZ's handler now. */
static void (*size_handler(void))(int)
{
    struct sigaction now;
    sigaction(SIGXFSZ, NULL, &now);
    return now.sa_handler;
}

/* SIGXFSZ is ignored from the first open to the last commit or abort (a
 * closed file not yet committed included, as r:save holds one while HDF5
 * writes it), a failed open or close leaves no hold, and the handler there
 * before is restored. */
static void check_size_signal(void)
{
    struct sigaction handler;
    memset(&handler, 0, sizeof handler);
    handler.sa_handler = on_size_signal;
    sigemptyset(&handler.sa_mask);
    sigaction(SIGXFSZ, &handler, NULL);
    mq_atomic_file a, b;
    mq_error err;
    CHECK(mq_atomic_open(&a, in_dir("a.txt"), &err) == MQ_OK, "%s", err.msg);
    CHECK(size_handler() == SIG_IGN, "SIGXFSZ not ignored while a file is open");
    CHECK(mq_atomic_open(&b, in_dir("b.txt"), &err) == MQ_OK, "%s", err.msg);
    fputs("b\n", b.f);
    CHECK(mq_atomic_commit(&b, &err) == MQ_OK, "%s", err.msg);
    CHECK(size_handler() == SIG_IGN, "SIGXFSZ restored while another file is open");
    fputs("a\n", a.f);
    CHECK(mq_atomic_close(&a, &err) == MQ_OK, "%s", err.msg);
    CHECK(size_handler() == SIG_IGN, "SIGXFSZ restored before the commit");
    mq_atomic_abort(&a);
    CHECK(size_handler() == on_size_signal, "SIGXFSZ's handler not restored");
    CHECK(strcmp(content(in_dir("b.txt")), "b\n") == 0 && access(in_dir("a.txt"), F_OK) != 0,
          "b committed, a given up");
    CHECK(mq_atomic_open(&a, in_dir("no/such/a.txt"), &err) != MQ_OK, "a missing directory");
    CHECK(size_handler() == on_size_signal, "a failed open holds SIGXFSZ");
    struct stat st;
    if (stat("/dev/full", &st) == 0) {
        CHECK(mq_atomic_open(&a, "/dev/full", &err) == MQ_OK, "%s", err.msg);
        fputs("a\n", a.f);
        CHECK(mq_atomic_close(&a, &err) != MQ_OK, "/dev/full closed without an error");
        CHECK(size_handler() == on_size_signal, "a failed close holds SIGXFSZ");
        mq_atomic_abort(&a); /* after a failed close: nothing more to give up */
        CHECK(size_handler() == on_size_signal, "an abort after a failed close");
    }
    CHECK(size_signals == 0, "SIGXFSZ delivered %d times", (int)size_signals);
    remove(in_dir("b.txt"));
    signal(SIGXFSZ, SIG_DFL);
}

/* The fields of the first record of the CSV file path as an RFC 4180
 * reader splits them (at most max, each up to 127 bytes), into fields;
 * their count, and the number of records of the file into *records. */
static int csv_header(const char *path, char fields[][128], int max, int *records)
{
    FILE *f = fopen(path, "r");
    int n = 0, len = 0, quoted = 0, c;
    *records = 0;
    while (f && (c = fgetc(f)) != EOF) {
        if (quoted) {
            if (c == '"') {
                int next = fgetc(f);
                if (next != '"') {
                    quoted = 0;
                    ungetc(next, f);
                    continue;
                }
            }
        } else if (c == '"') {
            quoted = 1;
            continue;
        } else if (c == ',' || c == '\n') {
            if (*records == 0 && n < max)
                fields[n++][len < 127 ? len : 127] = '\0';
            len = 0;
            *records += c == '\n';
            continue;
        }
        if (*records == 0 && n < max && len < 127)
            fields[n][len] = (char)c;
        len++;
    }
    if (f)
        fclose(f);
    return n;
}

/* A study whose input, series and scalar names hold quotes, commas and
 * newlines: its samples CSV has one record per sample after the header,
 * and the header's fields are the names. */
static void check_quoted_names(void)
{
    enum { N = 4, T = 2 };
    mq_germ g = MQ_GERM_NORMAL;
    mq_dist in = { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
    mq_design d;
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_MC, &g, 1, N, 1, &d, &err) == MQ_OK, "%s", err.msg);
    const char *input = "x \"1\", y", *series = "line\nbreak", *scalars[2] = { "a,b", "\"" };
    double times[T] = { 0, 0.5 }, y[T + 2] = { 1, 2, 3, 4 };
    mq_study_shape shape = { T, times, 1, &series, NULL, 2, scalars, NULL, &in, &input, NULL };
    mq_study *study = mq_study_new(&d, &shape, 1e9, &err);
    CHECK(study != NULL, "%s", err.msg);
    for (int i = 0; i < N; i++)
        mq_study_set(study, i, y);
    mq_result *r = mq_result_new(study, NULL, &err);
    const char *path = in_dir("names.csv");
    CHECK(mq_result_write_samples(r, path, &err) == MQ_OK, "%s", err.msg);
    char fields[16][128];
    int records, n = csv_header(path, fields, 16, &records);
    const char *want[] = { "sample", "state", "xi:x \"1\", y", "x \"1\", y", "a,b", "\"",
                           "line\nbreak@0", "line\nbreak@0.5" };
    int nwant = (int)(sizeof want / sizeof *want);
    CHECK(n == nwant, "%d fields in the header, want %d", n, nwant);
    for (int k = 0; k < n && k < nwant; k++)
        CHECK(strcmp(fields[k], want[k]) == 0, "field %d: '%s', want '%s'", k + 1, fields[k],
              want[k]);
    CHECK(records == N + 1, "%d records, want the header and %d samples", records, N);
    remove(path);
    mq_result_free(r);
    mq_study_free(study);
    mq_design_free(&d);
}

/* With mq_atomic_discard every atomic write goes nowhere: an existing
 * file stays as it was and no file is made; without it, the same writes
 * land (what a program's own ranks need). */
static void check_discard(void)
{
    char kept[512], none[512]; /* in_dir's buffer is reused */
    snprintf(kept, sizeof kept, "%s", in_dir("kept.csv"));
    snprintf(none, sizeof none, "%s", in_dir("none.csv"));
    put(kept, "as it was\n");
    mq_error err;
    mq_atomic_discard(1);
    CHECK(write_moments(kept, &err) == MQ_OK && write_moments(none, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(strcmp(content(kept), "as it was\n") == 0, "a discarded write replaced the file");
    CHECK(access(none, F_OK) != 0, "a discarded write made a file");
    mq_atomic_discard(0);
    CHECK(write_moments(none, &err) == MQ_OK, "%s", err.msg);
    CHECK(access(none, F_OK) == 0 && strncmp(content(none), "t,", 2) == 0,
          "the write after the discard: '%s'", content(none));
    remove(kept);
    remove(none);
}

int main(void)
{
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
    check_size_signal();
    check_quoted_names();
    check_discard();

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
