/*
 * test_mpc_batch.c - the MPC's batch against its lanes alone, bit for bit.
 *
 * The MPC plugin's source is built here as a loadable module, so that the
 * test holds the thrust-vector component itself, not its adapter: MQ_BATCH
 * instances, and their twins, for the seed's quadrotor along a square;
 * batch_new must accept them (the inner controller does batch); then at
 * every update time over many periods the lanes' states are drawn about
 * the reference, and now and then far from it so that the thrust limits
 * bind and a lane's QP holds active constraints (later dropping them,
 * which rotates its factors), with lanes left out of some updates. Each
 * due lane's thrust vector and active count from update_batch must equal
 * those of update on its twin, bit for bit, and a lane's failure its
 * twin's. Instances whose QPs differ (another horizon, other weights) are
 * refused a batch.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/mission.h"
#include "test_random.h"

/* The thrust-vector component of the module at path. */
static const mq_component *load_mpc(const char *path)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "test_mpc_batch: %s\n", dlerror());
        exit(2);
    }
    const mq_component *(*entry)(void) =
        (const mq_component *(*)(void))dlsym(h, MQ_PLUGIN_ENTRY);
    if (!entry) {
        fprintf(stderr, "test_mpc_batch: no entry in %s\n", path);
        exit(2);
    }
    return entry();
}

/* The component's parameters, its defaults with horizon `horizon`. */
static mq_params *params_with_horizon(const mq_component *c, double horizon)
{
    mq_params *p = mq_params_new(&c->schema);
    set_number(p, "horizon", horizon);
    return p;
}

int main(void)
{
    const mq_component *mpc = load_mpc(MPC_PLUGIN);
    const mq_thrust_ops *ops = mpc->ops.thrust;
    CHECK(MQ_OPTIONAL(mq_thrust_ops, ops, batch_new) && ops->batch_free && ops->update_batch,
          "the MPC offers batches");
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    const mq_component *plant = component(reg, MQ_KIND_PLANT, "quadrotor");
    mq_params *pp = mq_params_new(&plant->schema);
    mq_env penv = { .size = sizeof penv, .host = mq_host_services(), .dt = 1e-3, .duration = 10,
                    .nx = plant->ops.plant->nx, .nu = plant->ops.plant->nu };
    char msg[MQ_ERRMSG_SIZE];
    void *pself = plant->ops.plant->create(plant, mq_params_values(pp), &penv, msg, sizeof msg);
    mq_vehicle v = { 0 };
    plant->ops.plant->vehicle(pself, &v);
    static const double wp[] = { 0, 0, 1, 2, 0, 1, 2, 2, 1, 0, 2, 1 };
    mq_mission *mission = mq_mission_new(wp, 4, 1.0, NULL, 0);
    mq_env env = penv;
    env.mission = mission;
    env.vehicle = env.nominal = &v;
    double tilt = 30 * MQ_PI / 180, weight = v.mass * v.g;
    mq_thrust_env tenv = { sizeof tenv, &env, &v,
                           { tilt, 0.1 * weight, 0.8 * 4 * v.k_f * v.w_max * v.w_max }, 0.05 };
    mq_params *params = params_with_horizon(mpc, 10);
    const mq_value *values = mq_params_values(params);
    void *lane[MQ_BATCH], *twin[MQ_BATCH];
    for (int l = 0; l < MQ_BATCH; l++) {
        lane[l] = ops->create(mpc, values, &tenv, msg, sizeof msg);
        twin[l] = ops->create(mpc, values, &tenv, msg, sizeof msg);
        CHECK(lane[l] && twin[l], "create: %s", msg);
    }
    void *batch = ops->batch_new(lane, MQ_BATCH);
    CHECK(batch != NULL, "the MPC refuses a batch of %d lanes of one design", MQ_BATCH);
    int differ = 0, bound = 0, due_lanes = 0;
    double f[3 * MQ_BATCH] = { 0 }, x[MQ_X_ROTORS * MQ_BATCH];
    for (int k = 0; k < 1200 && batch; k++) {
        double t = k * 0.05, r[3], vr[3];
        mq_mission_reference(mission, t, r, vr);
        int due[MQ_BATCH], active[MQ_BATCH] = { 0 }, failed[MQ_BATCH] = { 0 };
        double far = k % 9 == 4 ? 3 : 0.05; /* far from the reference: the limits bind */
        for (int l = 0; l < MQ_BATCH; l++) {
            due[l] = k % 13 != l + 3;
            for (int a = 0; a < 3; a++) {
                x[(MQ_X_R + a) * MQ_BATCH + l] = r[a] + far * gauss();
                x[(MQ_X_V + a) * MQ_BATCH + l] = vr[a] + far * gauss();
                x[(MQ_X_ALPHA + a) * MQ_BATCH + l] = 0.05 * gauss();
                x[(MQ_X_OMEGA + a) * MQ_BATCH + l] = 0.1 * gauss();
            }
        }
        char errs[MQ_BATCH][MQ_ERRMSG_SIZE];
        ops->update_batch(batch, t, x, due, f, active, failed, errs[0], sizeof errs[0]);
        for (int l = 0; l < MQ_BATCH; l++) {
            if (!due[l])
                continue;
            double xl[MQ_X_ROTORS], fl[3] = { 0 };
            int al = 0;
            for (int i = 0; i < MQ_X_ROTORS; i++)
                xl[i] = x[i * MQ_BATCH + l];
            int fail = ops->update(twin[l], t, xl, fl, &al, msg, sizeof msg) != 0;
            due_lanes++;
            differ += fail != failed[l];
            if (fail || failed[l])
                continue;
            for (int a = 0; a < 3; a++)
                differ += memcmp(&fl[a], &f[a * MQ_BATCH + l], sizeof(double)) != 0;
            differ += al != active[l];
            bound += al > 0;
        }
    }
    CHECK(differ == 0, "%d thrust components, active counts or failures of %d updates differ "
          "from the lanes alone", differ, due_lanes);
    CHECK(bound > 100, "the limits bound in only %d of %d updates", bound, due_lanes);
    printf("%d lane updates in batches equal their lanes alone; limits bound in %d\n", due_lanes,
           bound);
    if (batch)
        ops->batch_free(batch);
    /* a lane of another horizon, and one of other weights (the same
     * horizon, another H): their QPs are other problems */
    for (int k = 0; k < 2; k++) {
        mq_params *other = params_with_horizon(mpc, k == 0 ? 12 : 10);
        if (k == 1)
            set_param(other, "q_position", 3, (const double[]){ 10, 10, 11 });
        void *odd = ops->create(mpc, mq_params_values(other), &tenv, msg, sizeof msg);
        void *mixed[2] = { lane[0], odd };
        void *refused = ops->batch_new(mixed, 2);
        CHECK(refused == NULL, "lanes of %s in one batch",
              k == 0 ? "horizons 10 and 12" : "different weights");
        if (refused)
            ops->batch_free(refused);
        ops->destroy(odd);
        mq_params_free(other);
    }
    for (int l = 0; l < MQ_BATCH; l++) {
        ops->destroy(lane[l]);
        ops->destroy(twin[l]);
    }
    mq_params_free(params);
    mq_mission_free(mission);
    plant->ops.plant->destroy(pself);
    mq_params_free(pp);
    mq_registry_free(reg);
    return check_report("test_mpc_batch");
}
