/*
 * h5_checked.h - HDF5 read and written through checks: a file being read
 * is untrusted input, so every attribute and dataset is checked for what
 * it is (a hard link inside the file, its class, charset, rank, extent,
 * its values all stored) before a byte of it is read, and every refusal
 * names the object and says what was expected and what was found. The
 * digests that tell a damaged file from a sound one are folded here, on
 * writing and on reading alike. Core-private: the study files' door to
 * HDF5 (study_save.c, study_load.c, study_meaning.c; the chunks written
 * through h5_chunks.c).
 */
#ifndef MQ_H5_CHECKED_H
#define MQ_H5_CHECKED_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

#include "mavuq/mavuq.h"

/* Caps on what a file may claim, checked before anything is allocated
 * for it: no product of counts below them overflows. */
#define H5C_MAX_ROWS 100000000.0      /* samples, times, outputs of one kind */
#define H5C_MAX_COLUMNS 100000.0      /* inputs */
#define H5C_MAX_TEXT (16u << 20)      /* bytes of one string */
#define H5C_MAX_STRINGS (1u << 30)    /* bytes of a dataset of strings */
#define H5C_MAX_ATTRIBUTES 64         /* attributes of one object */
#define H5C_MAX_OPTIONS 256           /* datasets of an options group */

/* A file being written or read: once an error is set, every helper does
 * nothing, so that a sequence of them reads as the layout it writes.
 * fold says which digest the datasets written or read now go into
 * (NULL: none). */
typedef struct {
    hid_t file;
    const char *path;
    mq_error *err;
    int failed;
    uint64_t digest;   /* of the datasets the loader reads (root attribute digest) */
    uint64_t meta;     /* of the attributes and options (root attribute digest_metadata) */
    uint64_t *fold;
    int compression;   /* writing: the deflate level of the datasets, 0 (none) to 9 */
} h5c;

/* What a dataset holds: numbers (float64), bytes
 * (1-byte integers: int8 states, uint8 saved states) or fixed-length
 * strings of ASCII or UTF-8. */
typedef enum { H5C_NUMBERS, H5C_BYTES, H5C_STRINGS } h5c_class;

/* The column count h5c_read takes for a vector. */
#define H5C_VECTOR ((hsize_t)-1)

/* Set the error of f (once): its path, the object (NULL: the file) and why. */
void h5c_fail(h5c *f, const char *object, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The path of name under loc ("/design/points"; loc's own path for name
 * NULL) into buf. */
void h5c_path(hid_t loc, const char *name, char *buf, size_t len);

/* ---- writing ---- */

/* A fixed-length UTF-8 string type of len bytes (at least 1). */
hid_t h5c_string_type(size_t len);
/* The dataset name (rank 1 or 2, dims) of type from data, chunked with a
 * checksum (and, at f->compression 1 to 9, shuffled and deflated, its
 * chunks filtered on every core), folded into *f->fold. */
void h5c_write_data(h5c *f, hid_t loc, const char *name, int rank, const hsize_t *dims,
                    hid_t type, const void *data);
/* n strings, string i being at(ctx, i), as a dataset of fixed-length strings. */
void h5c_write_strings(h5c *f, hid_t loc, const char *name, int n,
                       const char *(*at)(const void *, int), const void *ctx);
/* The scalar attribute name of loc: *v of type (a native number type), or
 * a string. */
void h5c_write_attr(h5c *f, hid_t loc, const char *name, hid_t type, const void *v);
void h5c_write_attr_string(h5c *f, hid_t loc, const char *name, const char *v);
/* A new group at name (absolute), or -1 with the error set. */
hid_t h5c_make_group(h5c *f, hid_t loc, const char *name);
void h5c_close_group(hid_t g);

/* ---- reading ---- */

/* Whether name under loc is there: 1, as a hard link to an object inside
 * the file; 0 when missing (an error unless optional); -1 refused. */
int h5c_exists(h5c *f, hid_t loc, const char *name, int optional, const char *expected);
/* The group name under loc, or -1 (missing: an error unless optional). */
hid_t h5c_open_group(h5c *f, hid_t loc, const char *name, int optional);
/* The rank (1 or 2) and dims of the dataset name under loc holding cls,
 * checked (see the top); -1 when missing (an error unless optional) or
 * refused. */
int h5c_dims(h5c *f, hid_t loc, const char *name, int optional, h5c_class cls, hsize_t dims[2]);
/* Whether the dataset name under loc holds strings: 1, 0 for another type
 * (h5c_dims says which it must be), -1 missing or refused. */
int h5c_holds_strings(h5c *f, hid_t loc, const char *name);
/* Read dataset name, rows x cols values (cols H5C_VECTOR: a vector of
 * rows) of cls, as mtype into out, folded into *f->fold. */
void h5c_read(h5c *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols, h5c_class cls,
              hid_t mtype, void *out);
/* The n strings of dataset name in one malloc'd block of n pointers
 * followed by their text, each checked by mq_text_check; NULL on failure. */
char **h5c_read_strings(h5c *f, hid_t loc, const char *name, int n);
/* The string attribute name of loc (object its path) in a malloc'd
 * string, checked by mq_text_check; NULL when missing (an error unless
 * optional) or refused. */
char *h5c_attr_text(h5c *f, hid_t loc, const char *object, const char *name, int optional);
/* The number attribute name of loc into *v: 1 when read, 0 missing (an
 * error unless optional), -1 refused. */
int h5c_attr_number(h5c *f, hid_t loc, const char *object, const char *name, int optional,
                    double *v);
/* The integer attribute name of loc in [lo, hi] into *v: as h5c_attr_number. */
int h5c_attr_int(h5c *f, hid_t loc, const char *object, const char *name, int optional,
                 double lo, double hi, int *v);
/* The unsigned 64-bit integer attribute name of loc (an integer type) into
 * *v: as h5c_attr_number. */
int h5c_attr_u64(h5c *f, hid_t loc, const char *object, const char *name, int optional,
                 uint64_t *v);

/* ---- digests ---- */

/* Fold the attributes of the objects /, /design, /inputs, /outputs,
 * /surrogate and /fit (but the digests themselves) into f->meta, as
 * mavuq(7) says (STUDY FILES); refuses an attribute that is neither a
 * string nor a number. The same on writing (once the rest is written)
 * and reading; the options' datasets are folded in as they are written
 * and read. */
void h5c_digest_metadata(h5c *f);
/* A digest as its attribute holds it: 16 lowercase hexadecimal digits. */
void h5c_digest_text(uint64_t digest, char buf[24]);

/* ---- file images ---- */

/* Make the image (size bytes) of a file still open in HDF5's core driver
 * the image of a closed one: HDF5 1.10 clears its superblock's flags of
 * an open writer in the image it gives, but leaves the superblock's
 * checksum that of the open file, so that no reader would open it; the
 * checksum is made again (superblock versions 2 and 3; others have none). */
void h5c_seal_image(unsigned char *image, size_t size);

/* A malloc'd block of n values of size bytes (room for one at least);
 * NULL with f failed when out of memory (or when f has failed already). */
void *h5c_block(h5c *f, size_t n, size_t size);

#endif
