/*
 * lhelp.c - uq.help([x]) (the shell's help): without an argument, what is
 * there; with a component constructor, a model, a component name, a
 * function, a scenario, a run, a result or a random input, what it is and
 * what it takes. Component help comes from the schemas, so it never drifts
 * from what the code checks.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lcalibrate.h"
#include "lmorris.h"
#include "lshapley.h"
#include "lreliability.h"
#include "lcomponents.h"
#include "lcontroller.h"
#include "ldefine.h"
#include "lexport.h"
#include "lhelp.h"
#include "lutil.h"
#include "lmodel.h"
#include "lplotdensity.h"
#include "lplotseries.h"
#include "lplottunnel.h"
#include "lrandom.h"
#include "lresult.h"
#include "lrun.h"
#include "lscenario.h"
#include "lstatistics.h"
#include "lbayes.h"
#include "lplotposterior.h"
#include "lstudy.h"
#include "lsurrogate.h"

/* One line per function of the module: its usage and doc, or for one that
 * takes a table of options, its schema. */
static const struct {
    const char *name, *usage, *doc;
    const lbind_options *options;
} functions[] = {
    { "components", "uq.components()", "every component: kind, name, version, doc, origin", NULL },
    { "scenario",
      "uq.scenario{ plant=, controller=, disturbance=, sensor=, waypoints=, speed=, ... }",
      "a scenario: s:run(), s:inputs(), s:pce{...}, s:surrogate{...}, s:montecarlo{...}, "
      "s:sobol{...}", NULL },
    { "simulate", "uq.simulate{ ... }", "uq.scenario{ ... }:run() in one call", NULL },
    { "normal", "uq.normal(mu, sigma [, name])", "a normal random input (Hermite germ)", NULL },
    { "uniform", "uq.uniform(a, b [, name])", "a uniform random input (Legendre germ)", NULL },
    { "lognormal", "uq.lognormal(mu_log, sigma_log [, name])",
      "a lognormal random input, exp(mu_log + sigma_log xi)", NULL },
    { "beta", "uq.beta(alpha, beta [, a, b] [, name])", "a beta random input on [a, b]", NULL },
    { "gamma", "uq.gamma(k, theta [, name])", "a gamma random input, shape k, scale theta", NULL },
    { "triangular", "uq.triangular(a, c, b [, name])", "a triangular random input, mode c", NULL },
    { "truncnormal", "uq.truncnormal(mu, sigma, lo, hi [, name])",
      "a normal random input restricted to [lo, hi]", NULL },
    { "weibull", "uq.weibull(k, lambda [, name])", "a Weibull random input", NULL },
    { "loguniform", "uq.loguniform(a, b [, name])", "a log-uniform random input on [a, b]", NULL },
    { "empirical", NULL, NULL, &lbind_empirical_options },
    { "distribution", NULL, NULL, &lbind_tabulated_options },
    { "correlate", "uq.correlate({ a, b, ... }, R) -> a, b, ...",
      "the inputs in a Gaussian copula: R the correlation of their normal scores", NULL },
    { "pce", "uq.pce(f, inputs, { method=, <its options>, samples=, design=, level=, seed=, "
      "scramble= })", "a surrogate (default: a PCE of order 2) of a Lua function of random "
      "inputs; help(uq.surrogate.<method>) lists a method's options", NULL },
    { "montecarlo", "uq.montecarlo(f, inputs, { samples=1000, design=, seed=, scramble=, "
                    "store=\"samples\" })",
      "Monte Carlo of a Lua function of random inputs", NULL },
    { "sobol", "uq.sobol(f, inputs, { samples=1000, design=, seed=, bootstrap=200, ci=0.95 })",
      "Sobol indices of a Lua function by pick-freeze, with bootstrap intervals", NULL },
    { "fit", "uq.fit{ inputs=, x = rows or \"file.csv\", y=, method=, <its options> }",
      "a surrogate fitted to samples from elsewhere (rows or a CSV file)", NULL },
    { "load", "uq.load(path)", "a result saved in an HDF5 study file by r:save", NULL },
    { "rank", "uq.rank() -> rank, size",
      "this process's rank in its MPI job (from 0) and the job's size (0, 1 without MPI)", NULL },
    { "shard", "uq.shard() -> i, n",
      "this process's shard (from 1) and the shard count under mavuq --shard i/n; nil outside "
      "a shard", NULL },
    { "merge", "uq.merge{ files }",
      "the result of an ensemble's shards (mavuq --shard i/n), fitted as it asks", NULL },
    { "load_plugin", "uq.load_plugin(path or name)",
      "load a plugin (a name is searched in the plugin directory and MAVUQ_PLUGIN_PATH)", NULL },
    { "plugins", "uq.plugins()", "the loaded plugins: kind, name, version, doc, origin, file",
      NULL },
    { "quiet", "uq.quiet(flag)", "silence (true) or show (false) the progress bar", NULL },
    { "clock", "uq.clock()", "seconds on a monotonic wall clock, to time long runs", NULL },
    { "help", "uq.help([x])", "this help; help(x) describes x", NULL },
    { "disturbance.define", NULL, NULL, &lbind_define_options },
    { "calibrate", NULL, NULL, &lbind_calibrate_options },
    { "controller.define", NULL, NULL, &lbind_controller_define_options },
    { "blas_threads", "uq.blas_threads()",
      "the threads of the BLAS (OpenBLAS's count; 0 for a BLAS without threads)", NULL },
    { "plot.tunnel", NULL, NULL, &lbind_tunnel_options },
    { "plot.pdf", NULL, NULL, &lbind_plot_pdf_options },
    { "plot.moments", NULL, NULL, &lbind_moments_options },
    { "plot.sobol", NULL, NULL, &lbind_plot_sobol_options },
    { "plot.histogram", NULL, NULL, &lbind_histogram_options },
    { "morris", NULL, NULL, &lbind_morris_options },
    { "shapley", NULL, NULL, &lbind_shapley_options },
    { "reliability", NULL, NULL, &lbind_reliability_options },
    { "bayes", NULL, NULL, &lbind_bayes_options },
    { "plot.posterior", NULL, NULL, &lbind_plot_posterior_options },
    { "samples", "uq.samples(rows) or uq.samples(posterior [, n]) -> { name = input }",
      "rows of values (a posterior's draws) as random inputs an ensemble draws whole rows of",
      NULL },
};

/* The methods that help(x.<method>) describes: of results (r:...) and runs. */
static const struct {
    const char *type, *name, *usage, *doc;
    const lbind_options *options;
} methods[] = {
    { RESULT_T, "refit", "r:refit{ method=, <its options> }",
      "a surrogate of r's samples fitted anew, by another method or other options, without "
      "running them", NULL },
    { RESULT_T, "enrich", "r:enrich{ samples = n }",
      "n more points continuing r's design; only they run, then fitted as r was", NULL },
    { RESULT_T, "points", "r:points()",
      "the germ points of r's done samples, in the order of r:sample", NULL },
    { RESULT_T, "save", NULL, NULL, &lbind_save_options },
    { RESULT_T, "mean", NULL, NULL, &lbind_moment_options[0] },
    { RESULT_T, "var", NULL, NULL, &lbind_moment_options[1] },
    { RESULT_T, "std", NULL, NULL, &lbind_moment_options[2] },
    { RESULT_T, "quantile", NULL, NULL, &lbind_quantile_options },
    { RESULT_T, "probability", NULL, NULL, &lbind_probability_options },
    { RESULT_T, "pdf", NULL, NULL, &lbind_pdf_options },
    { RESULT_T, "sobol", NULL, NULL, &lbind_sobol_options },
    { RESULT_T, "eval", NULL, NULL, &lbind_eval_options },
    { RESULT_T, "write_csv", NULL, NULL, &lbind_write_csv_options },
    { RUN_T, "write_csv", NULL, NULL, &lbind_run_csv_options },
    { RESULT_T, "shapley", NULL, NULL, &lbind_result_shapley_options },
};

static const char *const run_help =
    "a run: run.status, run.reason, run.t_end, #run; run:times(), run:series(name), "
    "run:sample(i), run:final(), run:channels(), run:metrics(), "
    "run:write_csv(path [, columns [, options]]); help(run.<method>) lists a method's options";
static const char *const result_help =
    "a result: r:mean(name [, t] [, options]), r:var, r:std, r:min(name [, t]), r:max, "
    "r:quantile(name, q or {q...} [, t] [, options]), "
    "r:probability(name, \"<\" or \">\", threshold [, t] [, options]), "
    "r:pdf(name [, t] [, options]), r:sample, "
    "r:sobol(name [, t] [, options]), r:shapley(name [, t] [, options]), "
    "r:loo, r:eval(x or points [, options]), r:coefficients, r:terms(), r:times(), "
    "r:outputs(), "
    "r:metrics(), r:inputs(), r:failures(), r:write_csv(path [, names [, options]]), "
    "r:write_samples(path), r:save(path [, options]), r:points(), r:refit{ method=, ... }, "
    "r:enrich{ samples= }; fields kind, method, status, samples, store, done, nterms, cond, "
    "warning, description; help(r.<method>) lists a method's options";

/* Print tostring of the value at idx (a table as {a, b, ...}, a long one
 * cut after its first elements). */
static void print_value(lua_State *L, int idx)
{
    enum { SHOWN = 8 };
    int n = lua_istable(L, idx) ? (int)luaL_len(L, idx) : -1;
    int last = n > 2 * SHOWN ? SHOWN : n;
    printf(n >= 0 ? "{" : "");
    for (int k = n >= 0 ? 1 : 0; k <= (n >= 0 ? last : 0); k++) {
        lua_getglobal(L, "tostring");
        if (n >= 0)
            lua_rawgeti(L, idx, k);
        else
            lua_pushvalue(L, idx);
        lua_call(L, 1, 1);
        printf("%s%s", k > 1 ? ", " : "", lua_tostring(L, -1));
        lua_pop(L, 1);
    }
    if (last < n)
        printf(", ... %d more", n - last);
    printf(n >= 0 ? "}" : "");
}

/* Print the parameters of the model at midx: kind, doc, what each number
 * must be, and the value (`label`: "default" or "now"; random inputs show
 * as such), then the presets. */
static void print_params(lua_State *L, const mq_component *c, int midx, const char *label)
{
    const mq_schema *s = &c->schema;
    printf(c->kind == MQ_KIND_SURROGATE ? "options:\n" : "parameters:\n");
    for (int i = 0; i < s->nparams; i++) {
        const mq_param *p = &s->params[i];
        char kind[32], expect[160];
        if (p->type == MQ_VECTOR || p->type == MQ_TABLE)
            snprintf(kind, sizeof kind, "%s of %s%d", p->type == MQ_VECTOR ? "vector" : "rows",
                     p->flags & MQ_LEADING ? "up to " : "", p->size);
        else
            snprintf(kind, sizeof kind, "%s", p->type == MQ_CHOICE    ? "choice"
                                              : p->type == MQ_INTEGER ? "integer"
                                                                      : "number");
        if (p->type == MQ_CHOICE)
            snprintf(expect, sizeof expect, "one of %s", p->choices);
        else
            mq_param_expectation(p, expect, sizeof expect);
        printf("  %-16s %-12s %s\n  %-16s %-12s %s%s; %s ", p->name, kind, p->doc, "", "",
               p->type == MQ_VECTOR || p->type == MQ_TABLE ? "each " : "", expect, label);
        lua_getfield(L, midx, p->name);
        print_value(L, lua_gettop(L));
        lua_pop(L, 1);
        printf("\n");
    }
    for (int k = 0; k < s->npresets; k++)
        printf("preset %s: %s\n", s->presets[k].name, s->presets[k].doc);
}

/* The component of the registry at reg_idx named name, of any kind. */
static const mq_component *component_named(lua_State *L, const char *name)
{
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    for (int i = 0; i < mq_registry_count(rb->reg); i++)
        if (strcmp(mq_registry_at(rb->reg, i)->name, name) == 0)
            return mq_registry_at(rb->reg, i);
    return NULL;
}

/* The channels component c records, with their units. */
static void print_channels(const mq_component *c)
{
    int n = mq_component_channel_count(c);
    if (n == 0)
        return;
    printf("records:");
    for (int i = 0; i < n; i++) {
        const mq_channel *ch = mq_component_channel(c, i);
        printf("%s %s%s%s%s", i ? "," : "", ch->name, ch->unit[0] ? " [" : "", ch->unit,
               ch->unit[0] ? "]" : "");
    }
    printf("\n");
}

/* Help on component c; midx is a model of it, or 0 for its defaults. */
static void print_component(lua_State *L, const mq_component *c, int midx)
{
    printf("%s (%s, version %s): %s\n", c->name, mq_kind_name(c->kind), c->version, c->doc);
    if (c->kind == MQ_KIND_SURROGATE)
        printf("fit it with s:surrogate{ method = \"%s\", option = value, ... }, or give "
               "uq.surrogate.%s{ option = value, ... } as the method\n", c->name, c->name);
    else
        printf("make one with uq.%s.%s{ name = value, ... }\n", mq_kind_name(c->kind), c->name);
    print_channels(c);
    if (!midx) {
        lbind_push_model(L, c, NULL, NULL, 0);
        print_params(L, c, lua_gettop(L), "default");
        lua_pop(L, 1);
    } else {
        print_params(L, c, midx, "now");
    }
}

/* help() without an argument. */
static void overview(lua_State *L)
{
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    printf("mavuq %s: uncertainty quantification of multirotor flight\n\ncomponents "
           "(help(uq.<kind>.<name>) for their parameters):\n", MQ_VERSION_STRING);
    for (int i = 0; i < mq_registry_count(rb->reg); i++) {
        const mq_component *c = mq_registry_at(rb->reg, i);
        printf("  %-12s %-14s %s\n", mq_kind_name(c->kind), c->name, c->doc);
    }
    printf("\nfunctions:\n");
    for (size_t k = 0; k < sizeof functions / sizeof *functions; k++) {
        const lbind_options *o = functions[k].options;
        if (o)
            lbind_options_push_usage(L, o);
        printf("  %-44s %s\n", o ? lua_tostring(L, -1) : functions[k].usage,
               o ? o->doc : functions[k].doc);
        if (o)
            lua_pop(L, 1);
    }
    printf("\nmodels, scenarios, runs, results and random inputs print themselves; "
           "help(x) describes x.\n");
}

/* Push the value at the dotted path name ("plot.tunnel") in the table at
 * idx, or nil. */
static void push_dotted(lua_State *L, int idx, const char *name)
{
    lua_pushvalue(L, idx);
    while (*name) {
        size_t n = strcspn(name, ".");
        lua_pushlstring(L, name, n);
        if (lua_istable(L, -2)) {
            lua_gettable(L, -2);
        } else {
            lua_pop(L, 1);
            lua_pushnil(L);
        }
        lua_remove(L, -2);
        name += n + (name[n] == '.');
    }
}

/* Print the help of a function: its schema's, or its usage and doc. */
static void print_function(lua_State *L, const char *usage, const char *doc,
                           const lbind_options *options)
{
    if (options)
        lbind_options_print(L, options);
    else
        printf("%s\n  %s\n", usage, doc);
}

/* Push method `name` of the metatable `type` (its __index's upvalue 1
 * holds the methods), or nil. */
static void push_method(lua_State *L, const char *type, const char *name)
{
    int top = lua_gettop(L);
    luaL_getmetatable(L, type);
    if (lua_getfield(L, -1, "__index") == LUA_TFUNCTION && lua_getupvalue(L, -1, 1) &&
        lua_istable(L, -1))
        lua_getfield(L, -1, name);
    else
        lua_pushnil(L);
    lua_replace(L, top + 1);
    lua_settop(L, top + 1);
}

/* Help on the function at idx when it is one of the module's or a method
 * that methods[] describes; returns whether it was. */
static int function_help(lua_State *L, int idx)
{
    if (lua_tocfunction(L, idx) == lbind_model_new) {
        lua_getupvalue(L, idx, 2);
        const mq_component *c = lua_touserdata(L, -1);
        lua_pop(L, 1);
        print_component(L, c, 0);
        return 1;
    }
    lua_getfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    for (size_t k = 0; k < sizeof functions / sizeof *functions; k++) {
        push_dotted(L, lua_gettop(L), functions[k].name);
        int same = lua_rawequal(L, -1, idx);
        lua_pop(L, 1);
        if (same) {
            print_function(L, functions[k].usage, functions[k].doc, functions[k].options);
            lua_pop(L, 1);
            return 1;
        }
    }
    lua_pop(L, 1);
    for (size_t k = 0; k < sizeof methods / sizeof *methods; k++) {
        push_method(L, methods[k].type, methods[k].name);
        int same = lua_rawequal(L, -1, idx);
        lua_pop(L, 1);
        if (same) {
            print_function(L, methods[k].usage, methods[k].doc, methods[k].options);
            return 1;
        }
    }
    return 0;
}

int lbind_help(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.help", "([x])");
    if (lua_isnoneornil(L, 1)) {
        overview(L);
        return 0;
    }
    model *m = luaL_testudata(L, 1, MODEL_T);
    random_input *r = lbind_test_random(L, 1);
    if (m && m->c)
        print_component(L, m->c, 1);
    else if (r) {
        lbind_push_random_string(L, r);
        double mean, var;
        mq_dist_moments(&r->dist, &mean, &var);
        printf("random input %s: mean %.6g, std %.6g; germ %s%s; bind it to a number parameter "
               "or a vector element\n",
               lua_tostring(L, -1), r->offset + r->scale * mean, fabs(r->scale) * sqrt(var),
               mq_dist_germ(&r->dist) == MQ_GERM_NORMAL    ? "standard normal (Hermite)"
               : mq_dist_germ(&r->dist) == MQ_GERM_UNIFORM ? "uniform on [-1, 1] (Legendre)"
                                                           : lbind_germ_name(mq_dist_germ(&r->dist)),
               r->dist.kind > MQ_DIST_LOGNORMAL ? ", (x - mean) / std with its own polynomials"
                                                : "");
    } else if (luaL_testudata(L, 1, SCENARIO_T)) {
        lua_getglobal(L, "tostring");
        lua_pushvalue(L, 1);
        lua_call(L, 1, 1);
        printf("%s\nmethods: s:run(), s:inputs(), s:pce{ order=, samples=, design=, level=, "
               "seed=, threads=, truncation=, outputs= }, s:surrogate{ method=, <its options>, "
               "samples=, design=, level=, seed=, threads=, outputs= }, s:montecarlo{ "
               "samples=, design=, seed=, threads=, outputs=, store= }\n", lua_tostring(L, -1));
    } else if (luaL_testudata(L, 1, RUN_T)) {
        printf("%s\n", run_help);
    } else if (luaL_testudata(L, 1, RESULT_T)) {
        lua_getglobal(L, "tostring");
        lua_pushvalue(L, 1);
        lua_call(L, 1, 1);
        printf("%s\n%s\n", lua_tostring(L, -1), result_help);
    } else if (lua_type(L, 1) == LUA_TSTRING && component_named(L, lua_tostring(L, 1))) {
        print_component(L, component_named(L, lua_tostring(L, 1)), 0);
    } else if (!((lua_isfunction(L, 1) || lua_istable(L, 1)) && function_help(L, 1))) {
        printf("no help for this %s; help() lists what there is\n", luaL_typename(L, 1));
    }
    fflush(stdout);
    return 0;
}
