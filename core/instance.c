/*
 * instance.c - the generic wrappers around the ops of a component: they
 * make and destroy its instances, and give the defaults of the optional
 * ops (no destroy: nothing to free; no initial state: zeros; no vehicle:
 * none; no capabilities: a function of the parameters alone), so that no
 * caller looks into an ops table.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "instance.h"
#include "mavuq/multirotor.h"

void *mq_component_create(const mq_component *c, const mq_value *p, const mq_env *env,
                          char *err, size_t errlen)
{
    mq_env full = *env;
    full.size = sizeof full;
    full.host = mq_host_services();
    void *self = NULL;
    switch (c->kind) {
    case MQ_KIND_PLANT:
        self = c->ops.plant->create(c, p, &full, err, errlen);
        break;
    case MQ_KIND_CONTROLLER:
        self = c->ops.controller->create(c, p, &full, err, errlen);
        break;
    case MQ_KIND_DISTURBANCE:
        self = c->ops.disturbance->create(c, p, &full, err, errlen);
        break;
    case MQ_KIND_SENSOR:
        self = c->ops.sensor->create(c, p, &full, err, errlen);
        break;
    default:
        snprintf(err, errlen, "a %s has no instances", mq_kind_name(c->kind));
        break;
    }
    if (errlen > 0)
        err[errlen - 1] = '\0'; /* a message left unterminated */
    return self;
}

void mq_component_destroy(const mq_component *c, void *self)
{
    void (*destroy)(void *) = NULL;
    if (!self)
        return;
    if (c->kind == MQ_KIND_PLANT)
        destroy = MQ_OPTIONAL(mq_plant_ops, c->ops.plant, destroy);
    else if (c->kind == MQ_KIND_CONTROLLER)
        destroy = MQ_OPTIONAL(mq_controller_ops, c->ops.controller, destroy);
    else if (c->kind == MQ_KIND_DISTURBANCE)
        destroy = MQ_OPTIONAL(mq_disturbance_ops, c->ops.disturbance, destroy);
    else if (c->kind == MQ_KIND_SENSOR)
        destroy = MQ_OPTIONAL(mq_sensor_ops, c->ops.sensor, destroy);
    if (destroy)
        destroy(self);
}

int mq_component_channel_count(const mq_component *c)
{
    if (c->kind == MQ_KIND_PLANT)
        return c->ops.plant->nx + c->ops.plant->nu;
    if (c->kind == MQ_KIND_CONTROLLER)
        return c->ops.controller->nsignals;
    if (c->kind == MQ_KIND_SENSOR)
        return c->ops.sensor->nsignals;
    return 0;
}

const mq_channel *mq_component_channel(const mq_component *c, int i)
{
    if (i < 0 || i >= mq_component_channel_count(c))
        return NULL;
    if (c->kind == MQ_KIND_CONTROLLER)
        return &c->ops.controller->signals[i];
    if (c->kind == MQ_KIND_SENSOR)
        return &c->ops.sensor->signals[i];
    int nx = c->ops.plant->nx;
    return i < nx ? &c->ops.plant->states[i] : &c->ops.plant->inputs[i - nx];
}

mq_instance *mq_instance_new(const mq_component *c, const mq_params *p, const mq_env *env,
                             mq_error *err)
{
    if (!c || !p || mq_params_schema(p) != &c->schema) {
        mq_error_set(err, MQ_ERR_INVALID, "instance: expected a component and a parameter set "
                     "of its schema");
        return NULL;
    }
    mq_error inner;
    if (mq_params_check_complete(p, &inner) != MQ_OK) {
        mq_error_set(err, MQ_ERR_INVALID, "%s: %s", c->name, inner.msg);
        return NULL;
    }
    mq_instance *in = malloc(sizeof *in);
    if (!in) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    char msg[MQ_ERRMSG_SIZE] = "";
    in->c = c;
    in->self = mq_component_create(c, mq_params_values(p), env, msg, sizeof msg);
    if (!in->self) {
        mq_error_set(err, MQ_ERR_MODEL, "%s: %.400s", c->name,
                     msg[0] ? msg : "refused its parameters");
        free(in);
        return NULL;
    }
    return in;
}

void mq_instance_free(mq_instance *in)
{
    if (!in)
        return;
    mq_component_destroy(in->c, in->self);
    free(in);
}

void mq_plant_initial_state(const mq_instance *in, double *x)
{
    const mq_plant_ops *ops = in->c->ops.plant;
    void (*initial)(void *, double *) = MQ_OPTIONAL(mq_plant_ops, ops, initial_state);
    if (initial)
        initial(in->self, x);
    else
        memset(x, 0, sizeof(double) * (size_t)ops->nx);
}

void mq_plant_deriv(const mq_instance *in, double t, const double *x, const double *u,
                    const mq_wrench *d, double *dx)
{
    in->c->ops.plant->deriv(in->self, t, x, u, d, dx);
}

int mq_plant_vehicle(const mq_instance *in, mq_vehicle *out)
{
    void (*vehicle)(void *, mq_vehicle *) = MQ_OPTIONAL(mq_plant_ops, in->c->ops.plant, vehicle);
    if (!vehicle)
        return -1;
    memset(out, 0, sizeof *out); /* a plant of an earlier minor fills a prefix */
    vehicle(in->self, out);
    mq_vehicle_rotors(out);
    return 0;
}

int mq_controller_update(const mq_instance *in, double t, const double *x, double *u,
                         double *signals, char *err, size_t errlen)
{
    return in->c->ops.controller->update(in->self, t, x, u, signals, err, errlen);
}

int mq_disturbance_eval(const mq_instance *in, double t, const double *x, mq_wrench *out,
                        char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    return in->c->ops.disturbance->eval(in->self, t, x, out, err, errlen);
}

unsigned mq_disturbance_capabilities(const mq_component *c, const mq_params *p, char *why,
                                     size_t whylen)
{
    char local[8];
    if (!why || whylen == 0) {
        why = local;
        whylen = sizeof local;
    }
    why[0] = '\0';
    unsigned (*caps)(const mq_component *, const mq_value *, char *, size_t) =
        c->kind == MQ_KIND_DISTURBANCE ? MQ_OPTIONAL(mq_disturbance_ops, c->ops.disturbance,
                                                     capabilities)
        : c->kind == MQ_KIND_SENSOR    ? MQ_OPTIONAL(mq_sensor_ops, c->ops.sensor, capabilities)
                                       : NULL;
    return caps ? caps(c, mq_params_values(p), why, whylen) : 0;
}
