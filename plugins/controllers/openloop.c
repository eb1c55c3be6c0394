/*
 * openloop.c - holds given rotor-speed commands: a constant `speed`, or a
 * piecewise-constant `schedule` of rows {t, w1, w2, w3, w4}. A row's command
 * applies from the integration step nearest its time t; before the first row
 * the command is `speed`. For identification runs and for testing a plant
 * alone.
 */
#include <stdlib.h>
#include <string.h>

#include "mavuq/plugin.h"

enum { P_SPEED, P_SCHEDULE, P_COUNT };
enum { NROT = 4, NCOL = NROT + 1 };

static const mq_param params[P_COUNT] = {
    { "speed", MQ_VECTOR, NROT, 0, NULL, 0, 0, 1e6, 0, "rad/s", NULL,
      "constant rotor speed commands (before the schedule's first row)" },
    { "schedule", MQ_TABLE, NCOL, 0, NULL, 0, 0, 1e6, 0, "s, rad/s", NULL,
      "rows {t, w1, w2, w3, w4}: from time t on, command w1..w4 (t increasing)" },
};

typedef struct {
    double speed[NROT];
    double *rows;  /* nrows * NCOL */
    int nrows;
    int next;      /* first row not yet applied */
    double current[NROT];
} openloop;

static void destroy(void *self)
{
    openloop *o = self;
    free(o->rows);
    free(o);
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    const mq_host *host = env->host;
    if (env->nu != NROT) {
        host->error(err, errlen, "expected a plant with %d rotor commands, got one with %d",
                    NROT, env->nu);
        return NULL;
    }
    double dt = env->dt;
    const mq_value *s = &p[P_SCHEDULE];
    int nrows = s->n / NCOL;
    for (int r = 1; r < nrows; r++)
        if (!(s->v[r * NCOL] > s->v[(r - 1) * NCOL])) {
            host->error(err, errlen, "schedule[%d]: expected a time after %g s, got %g s", r + 1,
                        s->v[(r - 1) * NCOL], s->v[r * NCOL]);
            return NULL;
        }
    openloop *o = calloc(1, sizeof *o);
    if (o && nrows > 0 && !(o->rows = malloc(sizeof(double) * (size_t)s->n))) {
        free(o);
        o = NULL;
    }
    if (!o) {
        host->error(err, errlen, "out of memory");
        return NULL;
    }
    if (nrows > 0)
        memcpy(o->rows, s->v, sizeof(double) * (size_t)s->n);
    o->nrows = nrows;
    /* a row's time is reached at the step that starts within half a step of it */
    for (int r = 0; r < nrows; r++)
        o->rows[r * NCOL] -= 0.5 * dt;
    memcpy(o->speed, p[P_SPEED].v, sizeof o->speed);
    memcpy(o->current, o->speed, sizeof o->current);
    return o;
}

static int update(void *self, double t, const double *x, double *u, double *signals, char *err,
                  size_t errlen)
{
    (void)x, (void)signals, (void)err, (void)errlen;
    openloop *o = self;
    while (o->next < o->nrows && t >= o->rows[o->next * NCOL]) {
        memcpy(o->current, o->rows + o->next * NCOL + 1, sizeof o->current);
        o->next++;
    }
    memcpy(u, o->current, sizeof o->current);
    return 0;
}

static const mq_controller_ops ops = {
    .size = sizeof ops, .create = create, .destroy = destroy, .update = update,
};

static const mq_component openloop_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_CONTROLLER, "openloop", "1.0",
    "holds given rotor-speed commands, constant or piecewise-constant",
    { params, P_COUNT, NULL, 0 },
    { .controller = &ops }, NULL,
};

MQ_PLUGIN(openloop)
{
    return &openloop_component;
}
