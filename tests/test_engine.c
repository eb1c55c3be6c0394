/*
 * test_engine.c - the ensemble engine through the C API alone: a C
 * function and a scenario as models; the run count (the nominal run once,
 * no sample run twice) plain, with a checkpoint, storing moments, in
 * shards and enriched; a checkpoint resumed after its process was killed
 * (SIGKILL) ending bit for bit where an uninterrupted run ends; streamed
 * moments equal to those of the stored samples; shards merged into the
 * whole study, and shards of another model refused naming the difference;
 * an interrupt that keeps what was done; a model's error and bad plans
 * refused naming the field; a model kept open for several designs; a
 * scenario whose mission's speed is a random input. Every output is
 * checked against the function evaluated again at the study's own points.
 */
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/engine.h"

/* The function of the tests: y1 = a + 2 b + a b^2, y2 = a b; its calls are
 * counted, and the call number `kill_at` (0: none) kills the process, the
 * number `stop_at` raises the interrupt, `fail_at` fails the sample. */
typedef struct {
    atomic_int calls;
    int kill_at, stop_at, fail_at;
    volatile sig_atomic_t stop;
} counter;

static void exact(const double *x, double *y)
{
    y[0] = x[0] + 2 * x[1] + x[0] * x[1] * x[1];
    y[1] = x[0] * x[1];
}

static int f(void *ctx, const double *x, double *y, char *why, size_t len)
{
    counter *c = ctx;
    int n = atomic_fetch_add(&c->calls, 1) + 1;
    if (c->kill_at && n == c->kill_at)
        raise(SIGKILL);
    if (c->stop_at && n == c->stop_at)
        c->stop = 1;
    if (c->fail_at && n == c->fail_at) {
        snprintf(why, len, "failed on purpose at call %d", n);
        return 1;
    }
    exact(x, y);
    return 0;
}

static mq_space *space;
static const char *const names[] = { "y1", "y2" };

static mq_model *model_of(counter *c, const char *fingerprint)
{
    mq_error err;
    mq_model *m = mq_function_model_new(f, c, 2, names, 1, fingerprint, &err);
    CHECK(m != NULL, "%s", err.msg);
    return m;
}

/* An ensemble of n points of `kind` made by the engine, as plan says. */
static mq_study *run(mq_model *m, int n, mq_plan *plan, mq_engine_report *rep)
{
    mq_design d = { n, 2, NULL, NULL, NULL };
    mq_study *s = NULL;
    mq_error err;
    if (mq_engine_run(m, space, &d, plan, &s, rep, &err) != MQ_OK) {
        fprintf(stderr, "engine: %s\n", err.msg);
        exit(2);
    }
    return s;
}

static mq_plan plan_of(mq_design_kind kind, int threads)
{
    mq_plan p;
    mq_plan_defaults(&p);
    p.kind = kind;
    p.design_seed = 11;
    p.threads = threads;
    p.design_name = mq_design_name(kind);
    return p;
}

/* Every done sample of s holds the function at its point. */
static int outputs_right(const mq_study *s)
{
    for (int i = 0; i < mq_study_samples(s); i++) {
        if (mq_study_state(s, i) != 1)
            continue;
        double x[2], y[2];
        mq_space_values(mq_study_space(s), mq_study_point(s, i), x);
        exact(x, y);
        if (mq_study_value(s, i, 0) != y[0] || mq_study_value(s, i, 1) != y[1])
            return 0;
    }
    return 1;
}

/* Whether two studies hold the same points, states and outputs, bit for bit. */
static int same_study(const mq_study *a, const mq_study *b)
{
    int n = mq_study_samples(a);
    if (n != mq_study_samples(b))
        return 0;
    for (int i = 0; i < n; i++) {
        if (memcmp(mq_study_point(a, i), mq_study_point(b, i), 2 * sizeof(double)) ||
            mq_study_state(a, i) != mq_study_state(b, i))
            return 0;
        for (int o = 0; mq_study_state(a, i) == 1 && o < 2; o++)
            if (memcmp(&(double){ mq_study_value(a, i, o) }, &(double){ mq_study_value(b, i, o) },
                       sizeof(double)))
                return 0;
    }
    return 1;
}

static void test_runs_and_threads(void)
{
    counter c1 = { 0 }, c2 = { 0 };
    mq_model *m1 = model_of(&c1, "f\n"), *m2 = model_of(&c2, "f\n");
    mq_plan p1 = plan_of(MQ_DESIGN_LHS, 1), p2 = plan_of(MQ_DESIGN_LHS, 2);
    mq_engine_report r1, r2;
    mq_study *one = run(m1, 200, &p1, &r1), *two = run(m2, 200, &p2, &r2);
    CHECK(c1.calls == 201 && r1.runs == 201, "200 samples: %d calls, %d runs", (int)c1.calls,
          r1.runs);
    CHECK(c2.calls == 201 && r2.runs == 201, "on 2 threads: %d calls", (int)c2.calls);
    CHECK(same_study(one, two), "1 and 2 threads differ");
    CHECK(outputs_right(one), "outputs are the function at the points");
    CHECK(mq_study_done(one) == 200 && r1.status == MQ_ENSEMBLE_COMPLETED, "done");
    CHECK(strcmp(mq_study_design_name(one), "lhs") == 0, "design name %s",
          mq_study_design_name(one));
    CHECK_CONTAINS(mq_study_fingerprint(one), "f\nstreams: seed 1");
    mq_study_free(one);
    mq_study_free(two);
    mq_model_free(m1);
    mq_model_free(m2);
}

/* Streamed moments: the same bits as the moments of the stored samples. */
static void test_moments(void)
{
    counter cs = { 0 }, cm = { 0 };
    mq_model *ms = model_of(&cs, "f\n"), *mm = model_of(&cm, "f\n");
    mq_plan ps = plan_of(MQ_DESIGN_SOBOL, 2), pm = plan_of(MQ_DESIGN_SOBOL, 2);
    pm.store = MQ_STORE_MOMENTS;
    mq_engine_report rs, rm;
    mq_study *kept = run(ms, 1000, &ps, &rs), *moments = run(mm, 1000, &pm, &rm);
    CHECK(cm.calls == 1001 && rm.runs == 1001, "moments of 1000: %d calls", (int)cm.calls);
    CHECK(!mq_study_keeps_samples(moments) && mq_study_folded(moments) == 1000, "folded");
    for (int o = 0; o < 2; o++) {
        mq_moments a, b;
        mq_study_moments(kept, o, &a);
        mq_study_moments(moments, o, &b);
        CHECK(memcmp(&a, &b, sizeof a) == 0, "output %d: streamed moments differ", o);
    }
    mq_study_free(kept);
    mq_study_free(moments);
    mq_model_free(ms);
    mq_model_free(mm);
}

/* What the plan's resumed hook was told: how often, what, and the model's
 * calls then (of counter c). */
typedef struct {
    int times, samples, n, calls_then;
    const counter *c;
} told_resume;

static void tell_resume(void *ctx, int samples, int n)
{
    told_resume *t = ctx;
    t->times++;
    t->samples = samples;
    t->n = n;
    t->calls_then = (int)t->c->calls;
}

/* A checkpoint: the run count with one, a resume from a complete one (the
 * plan's resumed hook told before any sample runs), and one resumed after
 * its process was killed. */
static void test_checkpoint(const char *dir)
{
    char path[512];
    snprintf(path, sizeof path, "%s/engine_checkpoint_%d.h5", dir, (int)getpid());
    unlink(path);
    counter whole_c = { 0 };
    mq_model *whole_m = model_of(&whole_c, "f\n");
    mq_plan plain = plan_of(MQ_DESIGN_MC, 2);
    mq_engine_report rep;
    mq_study *whole = run(whole_m, 1500, &plain, &rep);

    pid_t pid = fork();
    if (pid == 0) { /* killed at its call 700, after pieces of 64 were saved */
        counter c = { 0 };
        c.kill_at = 700;
        mq_model *m = model_of(&c, "f\n");
        mq_plan p = plan_of(MQ_DESIGN_MC, 1);
        p.checkpoint = path;
        p.checkpoint_every = 0;
        mq_study *s = run(m, 1500, &p, &rep);
        (void)s;
        _exit(3); /* not reached */
    }
    int status;
    waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL, "the child was killed");

    counter c = { 0 };
    mq_model *m = model_of(&c, "f\n");
    mq_plan p = plan_of(MQ_DESIGN_MC, 2);
    p.checkpoint = path;
    told_resume told = { 0, 0, 0, 0, &c };
    p.resumed = tell_resume;
    p.resumed_ctx = &told;
    mq_study *resumed = run(m, 1500, &p, &rep);
    CHECK(rep.resumed > 0 && rep.resumed < 700, "resumed %d samples", rep.resumed);
    CHECK(c.calls == 1500 - rep.resumed + 1 && rep.runs == (int)c.calls,
          "%d calls for %d samples not in the checkpoint", (int)c.calls, 1500 - rep.resumed);
    CHECK(told.times == 1 && told.samples == rep.resumed && told.n == 1500 &&
          told.calls_then == 1, "resumed told %d times: %d of %d, after %d calls", told.times,
          told.samples, told.n, told.calls_then);
    CHECK(same_study(whole, resumed), "the resumed ensemble differs from the whole one");

    counter again_c = { 0 };
    mq_model *again_m = model_of(&again_c, "f\n");
    mq_study *again = run(again_m, 1500, &p, &rep);
    CHECK(again_c.calls == 1 && rep.resumed == 1500, "a complete checkpoint: %d calls",
          (int)again_c.calls);
    CHECK(same_study(whole, again), "resumed from a complete checkpoint");

    /* another model's checkpoint is refused, naming the difference */
    counter other_c = { 0 };
    mq_model *other = model_of(&other_c, "g\n");
    mq_design d = { 1500, 2, NULL, NULL, NULL };
    mq_study *s = NULL;
    mq_error err;
    CHECK(mq_engine_run(other, space, &d, &p, &s, NULL, &err) == MQ_ERR_INVALID && !s,
          "another model resumed");
    CHECK_CONTAINS(err.msg, "was made by another ensemble: here 'g', there 'f'");
    /* and so is a model without a fingerprint */
    mq_model *blind = model_of(&other_c, NULL);
    CHECK(mq_engine_run(blind, space, &d, &p, &s, NULL, &err) == MQ_ERR_INVALID, "blind");
    CHECK_CONTAINS(err.msg, "checkpoint: expected a model with a fingerprint");
    unlink(path);
    mq_study_free(whole);
    mq_study_free(resumed);
    mq_study_free(again);
    mq_model_free(whole_m);
    mq_model_free(m);
    mq_model_free(again_m);
    mq_model_free(other);
    mq_model_free(blind);
}

/* Shards: each runs its share (and the nominal run), and merged they are
 * the whole study; a shard of another model is refused at the merge. */
static void test_shards(void)
{
    counter wc = { 0 };
    mq_model *wm = model_of(&wc, "f\n");
    mq_plan plain = plan_of(MQ_DESIGN_HALTON, 1);
    mq_engine_report rep;
    mq_study *whole = run(wm, 100, &plain, &rep), *merged = NULL;
    for (int k = 1; k <= 3; k++) {
        counter c = { 0 };
        mq_model *m = model_of(&c, "f\n");
        mq_plan p = plan_of(MQ_DESIGN_HALTON, 2);
        p.shard = k;
        p.shards = 3;
        mq_study *part = run(m, 100, &p, &rep);
        CHECK(c.calls == rep.hi - rep.lo + 1 && mq_study_done(part) == rep.hi - rep.lo,
              "shard %d: %d calls for samples %d..%d", k, (int)c.calls, rep.lo + 1, rep.hi);
        mq_error err;
        mq_study *next = merged ? mq_study_merge(merged, part, MQ_STUDY_MAX_BYTES, &err)
                                : mq_study_retain(part);
        CHECK(next != NULL, "merge: %s", err.msg);
        mq_study_free(merged);
        merged = next;
        mq_study_free(part);
        mq_model_free(m);
    }
    CHECK(merged && same_study(whole, merged), "the merged shards differ from the whole");
    counter oc = { 0 };
    mq_model *om = model_of(&oc, "g\n");
    mq_plan p = plan_of(MQ_DESIGN_HALTON, 1);
    p.shard = 1;
    p.shards = 3;
    mq_study *alien = run(om, 100, &p, &rep);
    mq_error err;
    CHECK(mq_study_merge(whole, alien, MQ_STUDY_MAX_BYTES, &err) == NULL, "alien merged");
    CHECK_CONTAINS(err.msg, "made by another ensemble: 'f' against 'g'");
    mq_study_free(alien);
    mq_study_free(whole);
    mq_study_free(merged);
    mq_model_free(wm);
    mq_model_free(om);
}

/* Enrichment: only the new points run, and the joined study is the
 * design of both counts at once. */
static void test_enrich(void)
{
    for (int kind = MQ_DESIGN_MC; kind <= MQ_DESIGN_SOBOL; kind++) {
        if (kind == MQ_DESIGN_LHS || mq_design_is_quadrature((mq_design_kind)kind))
            continue;
        counter c = { 0 }, wc = { 0 };
        mq_model *m = model_of(&c, "f\n"), *wm = model_of(&wc, "f\n");
        mq_plan p = plan_of((mq_design_kind)kind, 2);
        mq_engine_report rep;
        mq_study *part = run(m, 50, &p, &rep), *joined = NULL;
        c.calls = 0;
        mq_error err;
        CHECK(mq_engine_enrich(m, part, 30, &p, &joined, &rep, &err) == MQ_OK, "%s", err.msg);
        CHECK(c.calls == 31 && rep.runs == 31, "%s: %d calls to add 30", mq_design_name(kind),
              (int)c.calls);
        mq_study *whole = run(wm, 80, &p, &rep);
        CHECK(joined && same_study(whole, joined), "%s: enriched differs from 80 at once",
              mq_design_name(kind));
        mq_study_free(part);
        mq_study_free(joined);
        mq_study_free(whole);
        mq_model_free(m);
        mq_model_free(wm);
    }
}

/* The study keeps how its samples were made; a study saved and loaded is
 * enriched by that provenance alone (whatever design and seeds the plan
 * says), as if the whole design had run at once; points the caller gave
 * cannot be continued. */
static void test_provenance(const char *dir)
{
    char path[512];
    snprintf(path, sizeof path, "%s/engine_provenance_%d.h5", dir, (int)getpid());
    for (int scramble = 0; scramble <= 1; scramble++) {
        counter c = { 0 }, wc = { 0 };
        mq_model *m = model_of(&c, "f\n"), *wm = model_of(&wc, "f\n");
        mq_plan p = plan_of(MQ_DESIGN_SOBOL, 2);
        p.seed = 5;
        p.scramble = scramble;
        mq_engine_report rep;
        mq_study *part = run(m, 40, &p, &rep);
        const mq_provenance *made = mq_study_provenance(part);
        CHECK(made->runs && made->seed == 5 && made->made && made->design_seed == 11 &&
                  made->scramble == scramble,
              "provenance: runs %d seed %llu made %d design seed %llu scramble %d", made->runs,
              (unsigned long long)made->seed, made->made, (unsigned long long)made->design_seed,
              made->scramble);
        mq_error err;
        mq_result *r = mq_result_new(part, NULL, &err);
        CHECK(r && mq_result_save(r, path, NULL, &err) == MQ_OK, "save: %s", err.msg);
        mq_result *back = mq_result_load(path, NULL, NULL, &err);
        CHECK(back != NULL, "load: %s", err.msg);
        const mq_provenance *loaded = mq_study_provenance(mq_result_study(back));
        CHECK(loaded->runs == made->runs && loaded->seed == made->seed &&
                  loaded->made == made->made && loaded->design_seed == made->design_seed &&
                  loaded->scramble == made->scramble,
              "loaded: runs %d seed %llu made %d design seed %llu scramble %d", loaded->runs,
              (unsigned long long)loaded->seed, loaded->made,
              (unsigned long long)loaded->design_seed, loaded->scramble);
        mq_plan other = plan_of(MQ_DESIGN_MC, 1); /* its design and seeds are not the study's */
        other.design_seed = 99;
        other.seed = 98;
        other.scramble = !scramble;
        mq_study *joined = NULL;
        CHECK(mq_engine_enrich(m, mq_result_study(back), 24, &other, &joined, &rep, &err) ==
                  MQ_OK,
              "enrich the loaded study: %s", err.msg);
        mq_study *whole = run(wm, 64, &p, &rep);
        CHECK(joined && same_study(whole, joined) &&
                  !strcmp(mq_study_fingerprint(joined), mq_study_fingerprint(whole)),
              "scramble %d: the loaded study enriched differs from 64 runs at once", scramble);
        mq_study_free(joined);
        mq_study_free(whole);
        mq_result_free(back);
        mq_result_free(r);
        mq_study_free(part);
        mq_model_free(m);
        mq_model_free(wm);
    }
    unlink(path);
    counter c = { 0 };
    mq_model *m = model_of(&c, "f\n");
    double xi[4] = { 0.1, 0.2, -0.3, 0.4 };
    mq_design given = { 2, 2, xi, NULL, NULL };
    mq_plan p = plan_of(MQ_DESIGN_LHS, 1);
    mq_study *s = NULL, *joined = NULL;
    mq_error err;
    CHECK(mq_engine_run(m, space, &given, &p, &s, NULL, &err) == MQ_OK, "%s", err.msg);
    CHECK(s && mq_study_provenance(s)->runs && !mq_study_provenance(s)->made,
          "given points: made %d", s ? mq_study_provenance(s)->made : -1);
    CHECK(s && mq_engine_enrich(m, s, 5, &p, &joined, NULL, &err) != MQ_OK &&
              strstr(err.msg, "cannot be continued"),
          "given points enriched: %s", joined ? "made" : err.msg);
    mq_study_free(s);
    mq_model_free(m);
}

/* An interrupt keeps the samples done; a failure is a status; the model's
 * error and bad plans are errors naming the field. */
static void test_statuses(void)
{
    counter c = { 0 };
    c.stop_at = 41;
    c.fail_at = 7;
    mq_model *m = model_of(&c, "f\n");
    mq_plan p = plan_of(MQ_DESIGN_MC, 1);
    p.interrupt = &c.stop;
    mq_engine_report rep;
    mq_study *s = run(m, 100, &p, &rep);
    CHECK(rep.status == MQ_ENSEMBLE_INTERRUPTED && mq_study_pending(s) == 60,
          "interrupted: %d pending", mq_study_pending(s));
    CHECK(mq_study_state(s, 5) == -1, "the sample of call 7 failed");
    CHECK_CONTAINS(mq_study_reason(s, 5), "failed on purpose at call 7");
    CHECK(outputs_right(s), "outputs of an interrupted ensemble");
    mq_study_free(s);
    mq_model_free(m);

    mq_design d = { 10, 3, NULL, NULL, NULL };
    mq_error err;
    mq_model *n = model_of(&c, "f\n");
    CHECK(mq_engine_run(n, space, &d, &p, &s, NULL, &err) == MQ_ERR_INVALID, "dimensions");
    CHECK_CONTAINS(err.msg, "design: expected 2 dimensions (one per random input), got 3");
    d.d = 2;
    p.threads = -1;
    CHECK(mq_engine_run(n, space, &d, &p, &s, NULL, &err) == MQ_ERR_INVALID, "threads");
    CHECK_CONTAINS(err.msg, "threads: expected a number in [0, 1024]");
    p.threads = 1;
    p.shard = 4;
    p.shards = 3;
    CHECK(mq_engine_run(n, space, &d, &p, &s, NULL, &err) == MQ_ERR_INVALID, "shard");
    CHECK_CONTAINS(err.msg, "shard: expected shard i of n with 1 <= i <= n, got 4 of 3");
    p.shard = p.shards = 0;
    p.store = MQ_STORE_MOMENTS;
    p.checkpoint = "x.h5";
    CHECK(mq_engine_run(n, space, &d, &p, &s, NULL, &err) == MQ_ERR_INVALID, "moments");
    CHECK_CONTAINS(err.msg, "store: \"moments\" runs in one process or under MPI");
    mq_model_free(n);
}

/* A scenario as a model: 1 and 2 threads agree, the nominal run is made
 * once, and its fingerprint names its components and parameters. */
static void test_scenario(void)
{
    mq_error err;
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor"),
                       *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema),
              *sp = sim_settings(1e-3, 1, 10);
    double z[3] = { 0, 0, 1 }, w[4] = { 380, 380, 380, 380 };
    set_param(pp, "position", 3, z);
    set_param(pp, "rotor_speeds", 4, w);
    set_param(cp, "speed", 4, w);
    mq_binding bind = { MQ_PART_PLANT, mq_params_index(pp, "mass", &err), 0, 0, 1, 0 };
    mq_dist mass = { MQ_DIST_NORMAL, 0.429, 0.02, 0, 0, MQ_GERM_NORMAL };
    static const char *const channels[] = { "rz" };
    mq_ensemble_spec spec = {
        .loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp },
        .settings = sp, .ninputs = 1, .inputs = &mass, .nbindings = 1, .bindings = &bind,
        .nchannels = 1, .channels = channels };
    mq_space *sp1 = mq_space_new(1, &mass, NULL, NULL, &err);
    mq_model *m = mq_scenario_model_new(&spec, "extra text\n", &err);
    mq_design d = { 30, 1, NULL, NULL, NULL };
    mq_study *a = NULL, *b = NULL;
    mq_plan p = plan_of(MQ_DESIGN_LHS, 1);
    mq_engine_report ra, rb;
    CHECK(mq_engine_run(m, sp1, &d, &p, &a, &ra, &err) == MQ_OK, "%s", err.msg);
    p.threads = 2;
    CHECK(mq_engine_run(m, sp1, &d, &p, &b, &rb, &err) == MQ_OK, "%s", err.msg);
    CHECK(a && b && ra.runs == 31 && rb.runs == 31, "runs %d %d", ra.runs, rb.runs);
    int same = a && b;
    for (int i = 0; same && i < 30; i++)
        for (int o = 0; o < mq_study_outputs(a); o++)
            same &= mq_study_value(a, i, o) == mq_study_value(b, i, o);
    CHECK(same, "a scenario on 1 and 2 threads differs");
    CHECK_CONTAINS(mq_study_fingerprint(a), "plant quadrotor: mass = 0.42899999999999999");
    CHECK_CONTAINS(mq_study_fingerprint(a), "channels: rz\nextra text\nstreams: seed 1\n");
    mq_study_free(a);
    mq_study_free(b);
    mq_model_free(m);
    mq_space_free(sp1);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(sp);
    mq_registry_free(reg);
}

/* The mission as a part: a speed bound through an affine map of an input
 * moves each sample's reference to speed * t along the first segment; a
 * speed <= 0 fails its sample alone, naming the mission; the fingerprint
 * holds the mission's nominal parameters; a binding to the mission of a
 * loop without one is refused. */
static void test_scenario_mission(void)
{
    mq_error err;
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor"),
                       *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema),
              *sp = sim_settings(1e-3, 1, 10);
    const double wp[] = { 0, 0, 1, 2, 0, 1 };
    mq_mission *mission = mq_mission_new(wp, 2, 1, NULL, 0);
    /* speed = 2 x - 1.5, x uniform on [0.5, 1.5] (x = 1 + xi / 2) */
    mq_binding bind = { MQ_PART_MISSION, MQ_MISSION_SPEED, 0, 0, 2, -1.5 };
    mq_dist x = { MQ_DIST_UNIFORM, 0.5, 1.5, 0, 0, MQ_GERM_UNIFORM };
    static const char *const channels[] = { "ref_x" };
    mq_ensemble_spec spec = {
        .loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp,
                  .mission = mission },
        .settings = sp, .ninputs = 1, .inputs = &x, .nbindings = 1, .bindings = &bind,
        .nchannels = 1, .channels = channels };
    mq_space *space1 = mq_space_new(1, &x, NULL, NULL, &err);
    mq_model *m = mq_scenario_model_new(&spec, NULL, &err);
    double xi[] = { 0.8, -1, 0, -0.5 }, speed[] = { 1.3, -0.5, 0.5, 0 };
    mq_design d = { 4, 1, xi, NULL, NULL };
    mq_study *s = NULL;
    mq_plan p = plan_of(MQ_DESIGN_MC, 2);
    CHECK(m && mq_engine_run(m, space1, &d, &p, &s, NULL, &err) == MQ_OK, "%s", err.msg);
    CHECK(s && mq_study_times(s) == 11 && mq_study_done(s) == 2, "11 times, 2 done");
    for (int i = 0; s && i < 4; i++) {
        if (speed[i] <= 0) {
            CHECK(mq_study_state(s, i) == -1, "sample %d of speed %g ran", i, speed[i]);
            CHECK_CONTAINS(mq_study_reason(s, i), "mission: speed: expected a number > 0 m/s");
            continue;
        }
        for (int k = 0; k < 11; k++)
            CHECK_NEAR(mq_study_value(s, i, k), speed[i] * mq_study_time(s, k), 1e-12);
    }
    CHECK_CONTAINS(s ? mq_study_fingerprint(s) : "", "mission: speed = 1\n"
                   "mission: waypoints = 0 0 1 2 0 1\n");
    CHECK_CONTAINS(s ? mq_study_fingerprint(s) : "", "binding: part 10 parameter 1 [1]");
    mq_study_free(s);
    mq_model_free(m);
    spec.loop.mission = NULL;
    CHECK(mq_scenario_model_new(&spec, NULL, &err) == NULL, "a binding to no mission");
    CHECK_CONTAINS(err.msg, "bindings[1]: expected a part of the loop, got part 10");
    mq_space_free(space1);
    mq_mission_free(mission);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(sp);
    mq_registry_free(reg);
}

/* An open model: its nominal run once, then only the points asked for,
 * each design numbered from its first. */
static void test_open_model(void)
{
    counter c = { 0 };
    mq_model *m = model_of(&c, "f\n");
    mq_plan p = plan_of(MQ_DESIGN_MC, 2);
    mq_error err;
    mq_engine *e = mq_engine_open(m, space, &p, &err);
    CHECK(e != NULL && c.calls == 1, "open: %d calls", (int)c.calls);
    CHECK(e && mq_engine_shape(e)->nscalars == 2, "the shape");
    double xi[2 * 3] = { 0, 0, 0.5, -0.5, -1, 1 };
    mq_design d = { 3, 2, xi, NULL, NULL };
    mq_study *a = NULL, *b = NULL;
    mq_engine_report rep;
    CHECK(e && mq_engine_points(e, &d, 0, &a, &rep, &err) == MQ_OK && rep.runs == 3,
          "3 points: %d runs", rep.runs);
    CHECK(e && mq_engine_points(e, &d, 10, &b, &rep, &err) == MQ_OK && rep.runs == 3, "again");
    CHECK(c.calls == 7 && a && b && outputs_right(a) && outputs_right(b), "%d calls",
          (int)c.calls);
    p.store = MQ_STORE_MOMENTS;
    CHECK(mq_engine_open(m, space, &p, &err) == NULL, "moments in an open model");
    CHECK_CONTAINS(err.msg, "expected no checkpoint, shard or stored moments");
    mq_study_free(a);
    mq_study_free(b);
    mq_engine_close(e);
    mq_model_free(m);
}

int main(void)
{
    mq_dist in[2] = { { MQ_DIST_NORMAL, 1, 2, 0, 0, MQ_GERM_NORMAL },
                      { MQ_DIST_UNIFORM, 0, 1, 0, 0, MQ_GERM_UNIFORM } };
    static const char *const inames[] = { "a", "b" };
    mq_error err;
    space = mq_space_new(2, in, inames, NULL, &err);
    CHECK(space != NULL, "%s", err.msg);
    const char *dir = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    test_runs_and_threads();
    test_moments();
    test_checkpoint(dir);
    test_shards();
    test_enrich();
    test_provenance(dir);
    test_statuses();
    test_scenario();
    test_scenario_mission();
    test_open_model();
    mq_space_free(space);
    return check_report("test_engine");
}
