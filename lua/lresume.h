/*
 * lresume.h - the notes of an ensemble with a checkpoint (private to
 * lua/): that it resumed, and, interrupted, the call that resumes it.
 */
#ifndef LRESUME_H
#define LRESUME_H

#include <lua.h>

/* Who resumes from which file: the context of lbind_note_resumed. */
typedef struct {
    const char *fn, *checkpoint;
} lbind_resume_note;

/* The resumed hook of an mq_plan (ctx an lbind_resume_note): says on
 * stderr that fn resumed from its checkpoint, with samples of n done. */
void lbind_note_resumed(void *ctx, int samples, int n);
/* Push the text of the call fn with the options table at opts, as Lua
 * source: uq.pce(f, inputs, { ... }) for a function (function set), or
 * s:pce { ... } for a scenario's method; its fields sorted by name.
 * Returns the text. */
const char *lbind_push_call(lua_State *L, const char *fn, int function, int opts);
/* Say on stderr that fn's interrupted samples are in checkpoint too, and
 * that call (its text) resumes the ensemble. */
void lbind_note_checkpointed(const char *fn, const char *checkpoint, const char *call);

#endif
