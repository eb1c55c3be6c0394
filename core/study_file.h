/*
 * study_file.h - the layout of a study file (mavuq(7), STUDY FILES) that
 * study_save.c writes and study_load.c reads: plain HDF5 that h5dump and
 * h5py read. Attributes on the root say what the file is, its format
 * version and minor, the versions that wrote it and what made the
 * samples; groups /design, /inputs, /outputs and, for a surrogate,
 * /surrogate hold datasets of float64, int8, uint8 and fixed-length
 * strings. Every dataset is chunked with a Fletcher-32 checksum, the
 * metadata is written in the 1.8 format, which checksums it too, and two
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

/* What identifies a study file, and the format minor this build writes
 * (1: the attributes and options have their digest, digest_metadata; 2:
 * /design keeps its provenance, the attributes stream_seed, seed and
 * scramble, optional). */
#define FORMAT_NAME "mavuq study"
#define FORMAT_MINOR 2

/* The longest name of an input, an output or a unit the loader takes: the
 * API's own limit. */
#define NAME_MAX_BYTES 63

/* The columns of /outputs/moments, one row per output: count, mean, the
 * sums of the 2nd, 3rd and 4th central powers, min, max. */
enum { MOMENT_COLUMNS = 7 };

#endif
