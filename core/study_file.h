/*
 * study_file.h - the layout of a study file (mavuq(7), STUDY FILES) that
 * study_save.c writes and study_load.c reads: plain HDF5 that h5dump and
 * h5py read. Attributes on the root say what the file is, its format
 * version and minor, the versions that wrote it and what made the
 * samples; groups /design, /inputs, /outputs and, for a surrogate,
 * /surrogate hold datasets of float64, uint8 and fixed-length strings
 * (every choice by name: a choice option's, the states). Every
 * dataset is chunked with a Fletcher-32 checksum and, at a compression
 * level, shuffled and deflated; a matrix in chunks of at most 1 MiB cut
 * about as many times along its rows as along its columns, so that one
 * output over every sample and one sample over every output each read
 * about the square root of its chunks (h5_chunks.c). The metadata is
 * written in the 1.8 format, which checksums it too, and two
 * digests are attributes of the root: one of every dataset the loader
 * reads, one (format minor 1) of every attribute and option, so that a
 * damaged file is refused rather than read as other numbers.
 *
 * A surrogate is kept as its method's name, its options and the bytes of
 * its save op, and loaded by its load op; with an expansion, its terms and
 * coefficients are stored too, for other programs. A method without save
 * and load is refitted to the samples on loading. Core-private.
 */
#ifndef MQ_STUDY_FILE_H
#define MQ_STUDY_FILE_H

#include <string.h>

/* What identifies a study file, and the format minor this build writes
 * (1: the attributes and options have their digest, digest_metadata; 2:
 * /design keeps its provenance, the attributes stream_seed, seed and
 * scramble, optional; 3: every choice a string - an option that is a
 * choice its name, /outputs/state the samples' states by name, the root
 * attribute store - and the datasets deflated, see h5_chunks.c). */
#define FORMAT_NAME "mavuq study"
#define FORMAT_MINOR 3

/* A sample's state (mq_study_state: 1, -1, 0) as /outputs/state names it
 * from format minor 3, and back (-2: no state's name). */
static inline const char *study_state_name(int state)
{
    return state == 1 ? "done" : state < 0 ? "failed" : "pending";
}

static inline int study_state_lookup(const char *name)
{
    for (int state = -1; state <= 1; state++)
        if (strcmp(name, study_state_name(state)) == 0)
            return state;
    return -2;
}

/* The longest name of an input, an output or a unit the loader takes: the
 * API's own limit. */
#define NAME_MAX_BYTES 63

/* The columns of /outputs/moments, one row per output: count, mean, the
 * sums of the 2nd, 3rd and 4th central powers, min, max. */
enum { MOMENT_COLUMNS = 7 };

#endif
