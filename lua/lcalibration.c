/*
 * lcalibration.c - a calibration's fit as the table uq.calibrate returns:
 * the parameters by name with their standard errors and those on a bound,
 * the covariance, the residuals, the cost and s^2, the counts, the status,
 * the caution, and a report to print.
 */
#include <math.h>
#include <stdio.h>

#include <lauxlib.h>

#include "lcalibration.h"

/* By mq_calibrate_status. */
static const char *const status_names[] = { "converged", "max_evaluations", "interrupted",
                                            "at_bound" };

void lbind_push_calibration(lua_State *L, int names, int d, const mq_calibration *c, int m,
                            const char *method)
{
    lua_createtable(L, 0, 16);
    lua_pushvalue(L, names);
    lua_setfield(L, -2, "names");
    char report[64 * 140 + 160 + sizeof c->caution];
    size_t at = (size_t)snprintf(report, sizeof report, "%s: %s after %d evaluations, cost %.6g",
                                 method, status_names[c->status], c->evaluations, c->cost);
    const char *fields[2] = { "parameters", "std_errors" };
    for (int f = 0; f < 2; f++) {
        lua_createtable(L, 0, d);
        for (int j = 0; j < d; j++) {
            lua_rawgeti(L, names, j + 1);
            lua_pushnumber(L, f ? sqrt(c->cov[(size_t)j * (size_t)d + (size_t)j]) : c->x[j]);
            lua_settable(L, -3);
        }
        lua_setfield(L, -2, fields[f]);
    }
    for (int j = 0; j < d && at < sizeof report; j++) {
        lua_rawgeti(L, names, j + 1);
        at += (size_t)snprintf(report + at, sizeof report - at, "\n  %s = %.6g +- %.2g%s",
                               lua_tostring(L, -1), c->x[j],
                               sqrt(c->cov[(size_t)j * (size_t)d + (size_t)j]),
                               c->bound[j] < 0   ? " (on its lower bound)"
                               : c->bound[j] > 0 ? " (on its upper bound)"
                                                 : "");
        lua_pop(L, 1);
    }
    if (c->caution[0] && at < sizeof report)
        snprintf(report + at, sizeof report - at, "\n  caution: %s", c->caution);
    lua_pushstring(L, report);
    lua_setfield(L, -2, "report");
    lua_createtable(L, 0, 0);
    for (int j = 0; j < d; j++)
        if (c->bound[j]) {
            lua_rawgeti(L, names, j + 1);
            lua_pushstring(L, c->bound[j] < 0 ? "lower" : "upper");
            lua_settable(L, -3);
        }
    lua_setfield(L, -2, "at_bound");
    if (c->caution[0]) {
        lua_pushstring(L, c->caution);
        lua_setfield(L, -2, "caution");
    }
    lua_pushnumber(L, c->s2);
    lua_setfield(L, -2, "s2");
    lua_createtable(L, d, 0);
    for (int a = 0; a < d; a++) {
        lua_createtable(L, d, 0);
        for (int k = 0; k < d; k++) {
            lua_pushnumber(L, c->cov[(size_t)a * (size_t)d + (size_t)k]);
            lua_rawseti(L, -2, k + 1);
        }
        lua_rawseti(L, -2, a + 1);
    }
    lua_setfield(L, -2, "covariance");
    lua_createtable(L, m, 0);
    for (int i = 0; i < m; i++) {
        lua_pushnumber(L, c->r[i]);
        lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, "residuals");
    lua_pushnumber(L, c->cost);
    lua_setfield(L, -2, "cost");
    lua_pushinteger(L, c->evaluations);
    lua_setfield(L, -2, "evaluations");
    lua_pushinteger(L, c->iterations);
    lua_setfield(L, -2, "iterations");
    lua_pushstring(L, status_names[c->status]);
    lua_setfield(L, -2, "status");
    lua_pushstring(L, method);
    lua_setfield(L, -2, "method");
}

