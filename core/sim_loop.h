/*
 * sim_loop.h - one closed-loop run in the pieces that sim.c and
 * sim_batch.c share: the plan its settings make, its instances, its
 * record, and a step cut where the integration goes, so that a run
 * stepped alone and one stepped in a batch do the same at every step
 * (core-private).
 */
#ifndef MQ_SIM_LOOP_H
#define MQ_SIM_LOOP_H

#include <signal.h>

#include "run.h"

/* What the settings ask for. */
typedef struct {
    double dt, floor;
    long long steps, stride; /* steps in all, steps between recorded samples */
} sim_plan;

/* The instances of one run and the commands held over the current step. */
typedef struct {
    const mq_plant_ops *plant;
    void *plant_self;
    const mq_controller_ops *ctrl;
    void *ctrl_self;
    const mq_sensor_ops *sensor;      /* NULL: the controller sees the true state */
    void *sensor_self;
    int ndist;
    const mq_disturbance_ops *dist[MQ_MAX_DISTURBANCES];
    void *dist_self[MQ_MAX_DISTURBANCES];
    const mq_mission *mission;
    const double *u;
    const char *ctrl_name;            /* the components' names, for failures */
    const char *sensor_name;
    const char *dist_name[MQ_MAX_DISTURBANCES];
    int dist_failed;                  /* 1 + the disturbance that reported failure ... */
    char dist_msg[MQ_ERRMSG_SIZE];    /* ... for this reason */
} sim_instances;

/* The parts of a lane's row: state, commands, signals, reference, the
 * heading reference when the mission has headings, the disturbances' sum
 * (force, torque, wind) when there are any, then the sensor's signals. */
typedef struct {
    double *x, *u, *sig, *ref, *heading, *dist, *sensor_sig;
    int nref, nhead;
} sim_row;

/* One run in progress: its loop, instances, record and buffers. */
typedef struct {
    const mq_loop *loop;
    sim_instances s;
    mq_run *run;
    double *buf;          /* row, prev, seen and work in one block */
    double *row;          /* the record's row: state x first, then the commands u ... */
    double *prev;         /* the signals at the step before */
    double *seen;         /* the state the sensor gives */
    double *work;         /* RK4's */
    sim_row parts;        /* of row */
} sim_lane;

/* The plan of settings (the simulation settings' parameters). */
mq_errcode sim_read_settings(const mq_params *settings, sim_plan *pl, mq_error *err);

/* Check loop, make its instances and its run recording into place (NULL:
 * the run's own memory), set the initial state: a lane ready for step 0.
 * On error nothing is left. */
mq_errcode sim_lane_open(const mq_loop *loop, const sim_plan *pl, const mq_record_place *place,
                         sim_lane *lane, mq_error *err);

/* Whether step k records a sample. */
int sim_records_at(const sim_plan *pl, long long k);

/* The disturbances of s summed at (t, x) into sum, one at a time; a
 * failure is kept in s. */
void sim_disturbance_sum(sim_instances *s, double t, const double *x, mq_wrench *sum);

/* Disturbance j of s at (t, x) added into sum; a failure is kept in s. */
void sim_disturbance_eval(sim_instances *s, int j, double t, const double *x, mq_wrench *sum);

/* Add disturbance j's wrench d into sum, after checking that it is finite
 * (a failure is kept in s). */
void sim_disturbance_add(sim_instances *s, int j, const mq_wrench *d, mq_wrench *sum);

/* What precedes the integration from step k: the sensor, the controller's
 * update, the signals' metrics, the sample recorded at a record step (the
 * disturbances' sum there is `dist`, or, when NULL, evaluated here), the
 * end and the interrupt. 1 when the step is to be integrated, 0 when the
 * run has ended (its status says how). */
int sim_step_begin(sim_lane *lane, const sim_plan *pl, long long k, const mq_wrench *dist,
                   const volatile sig_atomic_t *interrupt);

/* sim_step_begin in its three parts, for a batch whose controller updates
 * its lanes together: the sensor (1, or 0 when the run has ended), the
 * controller's update from sim_controller_state (sim_controller_failed
 * when it failed, with its message msg of len bytes), then the rest
 * (sim_step_commanded, returning as sim_step_begin). */
int sim_step_sense(sim_lane *lane, const sim_plan *pl, long long k);
const double *sim_controller_state(const sim_lane *lane);
void sim_controller_failed(sim_lane *lane, const sim_plan *pl, long long k, char *msg,
                           size_t len);
int sim_step_commanded(sim_lane *lane, const sim_plan *pl, long long k, const mq_wrench *dist,
                       const volatile sig_atomic_t *interrupt);
/* sim_step_commanded in its three parts, for a batch that keeps the
 * signals' metrics itself: the commands checked (1 when finite, 0 when
 * the run has ended), the metrics of step k (the signals' sum of |change|
 * and largest value, over the steps k < steps), then the record, the end
 * and the interrupt (sim_step_close, returning as sim_step_begin). */
int sim_step_commands_finite(sim_lane *lane, const sim_plan *pl, long long k);
int sim_step_close(sim_lane *lane, const sim_plan *pl, long long k, const mq_wrench *dist,
                   const volatile sig_atomic_t *interrupt);

/* What follows the integration of step k: a disturbance's failure, a state
 * not finite, below the floor. 1 when the run goes on, 0 when it failed. */
int sim_step_end(sim_lane *lane, const sim_plan *pl, long long k);

/* Step the lane alone until its run has ended. */
void sim_lane_simulate(sim_lane *lane, const sim_plan *pl, const volatile sig_atomic_t *interrupt);

/* End the lane's run: its metrics, its buffers and instances freed; the
 * run into *out. */
void sim_lane_close(sim_lane *lane, mq_run **out);

#endif
