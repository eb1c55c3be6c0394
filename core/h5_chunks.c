/*
 * h5_chunks.c - the chunks of a dataset written through HDF5's shuffle,
 * deflate and Fletcher-32 filters, filtered here on every core (HDF5's
 * own deflate filter is one thread) and stored as they are
 * (H5Dwrite_chunk): the bytes HDF5's filters read back, in the chunk
 * shape that suits reading one output over every sample and one sample
 * over every output alike (h5_chunks.h).
 */
#include "h5_chunks.h"
#include "mavuq/uq.h"
#include "parallel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* The most bytes of one chunk, the fewest columns of a matrix's (unless
 * it has fewer), and the chunks deflated at once. */
#define CHUNK_BYTES (1 << 20)
#define CHUNK_WIDTH 64
#define CHUNK_BATCH 64

void h5_chunk_shape(int rank, const hsize_t *dims, size_t size, hsize_t chunk[2])
{
    double bytes = (double)dims[0] * (double)(rank > 1 ? dims[1] : 1) * (double)size;
    hsize_t cols = rank > 1 ? dims[1] : 1, k = (hsize_t)ceil(sqrt(bytes / CHUNK_BYTES));
    chunk[1] = rank > 1 && k > 1 ? (cols + k - 1) / k : cols;
    if (chunk[1] < CHUNK_WIDTH)
        chunk[1] = cols < CHUNK_WIDTH ? cols : CHUNK_WIDTH;
    hsize_t fit = CHUNK_BYTES / (chunk[1] * size);
    chunk[0] = fit < 1 ? 1 : fit < dims[0] ? fit : dims[0];
    fit = CHUNK_BYTES / (chunk[0] * size); /* the rows all in one chunk: wider ones */
    if (rank > 1 && fit > chunk[1])
        chunk[1] = fit < cols ? fit : cols;
    for (int i = 0; i < rank; i++) {
        hsize_t extent = i == 0 ? dims[0] : cols, pieces = (extent + chunk[i] - 1) / chunk[i];
        chunk[i] = (extent + pieces - 1) / pieces;
    }
}

/* HDF5's Fletcher-32 checksum of len bytes (H5_checksum_fletcher32): the
 * sums of big-endian 16-bit words, an odd last byte the high one of its. */
static uint32_t fletcher32(const unsigned char *data, size_t len)
{
    uint32_t sum1 = 0, sum2 = 0;
    for (size_t words = len / 2; words > 0;) {
        size_t block = words > 360 ? 360 : words; /* the sums cannot overflow */
        words -= block;
        for (; block > 0; block--, data += 2) {
            sum1 += (uint32_t)data[0] << 8 | data[1];
            sum2 += sum1;
        }
        sum1 = (sum1 & 0xffff) + (sum1 >> 16);
        sum2 = (sum2 & 0xffff) + (sum2 >> 16);
    }
    if (len % 2) {
        sum1 += (uint32_t)data[0] << 8;
        sum2 += sum1;
        sum1 = (sum1 & 0xffff) + (sum1 >> 16);
        sum2 = (sum2 & 0xffff) + (sum2 >> 16);
    }
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
    return sum2 << 16 | sum1;
}

/* The chunks of one dataset being deflated: its values (rank, dims,
 * elements of size bytes), its chunk shape, the deflate level, the batch
 * of chunks from `first` (chunk c at offset[c], its filtered bytes out[c],
 * bytes[c] of them), and its digest, made beside the first batch's chunks
 * (from the digest of its name, `digest`, when `digesting`). */
typedef struct {
    const unsigned char *data;
    int rank, level, digesting;
    hsize_t dims[2], chunk[2], per_row;
    size_t size, first;
    uint64_t digest;
    unsigned char done[CHUNK_BATCH + 1]; /* by index of the batch's loop */
    unsigned char *out[CHUNK_BATCH];
    size_t bytes[CHUNK_BATCH];
    hsize_t offset[CHUNK_BATCH][2];
} chunk_batch;

/* Whether the n bytes of plane look like noise that deflate cannot make
 * smaller (the low bytes of a state's mantissa), judged on every 4th byte:
 * hardly one the same as the byte before it (a held command repeats them)
 * and every value about as frequent (entropy above 7.9 bits). */
static int noise(const unsigned char *plane, size_t n)
{
    size_t count[256] = { 0 }, repeats = 0, seen = 0;
    for (size_t i = 1; i < n; i += 4, seen++) {
        count[plane[i]]++;
        repeats += plane[i] == plane[i - 1];
    }
    if (seen == 0 || repeats > seen / 50)
        return 0;
    double bits = 0;
    for (int k = 0; k < 256; k++)
        if (count[k])
            bits -= (double)count[k] / (double)seen * log2((double)count[k] / (double)seen);
    return bits > 7.9;
}

/* The deflate stream of the n bytes of each of the planes of in (n x
 * planes bytes) into out (len bytes; its length back in len): at level,
 * but a plane of noise in stored blocks, which cost no time and lose
 * nothing (deflateParams between planes); Z_OK or zlib's error. */
static int deflate_planes(const unsigned char *in, size_t n, size_t planes, int level,
                          unsigned char *out, uLongf *len)
{
    z_stream z = { 0 };
    int rc = deflateInit(&z, level);
    z.next_out = out;
    z.avail_out = (uInt)*len;
    for (size_t j = 0; rc == Z_OK && j < planes; j++) {
        rc = deflateParams(&z, noise(in + j * n, n) ? Z_NO_COMPRESSION : level,
                           Z_DEFAULT_STRATEGY);
        z.next_in = (unsigned char *)in + j * n;
        z.avail_in = (uInt)n;
        if (rc == Z_OK)
            rc = deflate(&z, j + 1 == planes ? Z_FINISH : Z_NO_FLUSH);
        if (rc == Z_STREAM_END)
            rc = Z_OK;
    }
    *len = z.total_out;
    deflateEnd(&z);
    return rc;
}

/* Chunk `first + i` of the batch through HDF5's filters: its elements
 * (those beyond the dataset's edge zero) shuffled into byte planes as
 * HDF5's shuffle filter does, a zlib stream of them (deflate_planes) as
 * its deflate filter reads, and its Fletcher-32 checksum appended,
 * little-endian (an mq_parallel_for body). */
static int filter_chunk(void *ctx, int i, char *err, size_t errlen)
{
    chunk_batch *b = ctx;
    size_t c = b->first + (size_t)i, cols = b->rank > 1 ? (size_t)b->dims[1] : 1;
    size_t crows = (size_t)b->chunk[0], ccols = (size_t)b->chunk[1];
    size_t row0 = c / (size_t)b->per_row * crows, col0 = c % (size_t)b->per_row * ccols;
    size_t count = crows * ccols, size = b->size;
    b->offset[i][0] = row0;
    b->offset[i][1] = col0;
    unsigned char *planes = calloc(count, size);
    uLongf len = compressBound((uLong)(count * size)) + 64 * (uLong)size; /* a block per plane */
    b->out[i] = malloc(len + 4);
    if (!planes || !b->out[i]) {
        free(planes);
        snprintf(err, errlen, "out of memory");
        return 1;
    }
    for (size_t r = 0; r < crows && row0 + r < (size_t)b->dims[0]; r++) {
        const unsigned char *v = b->data + ((row0 + r) * cols + col0) * size;
        unsigned char *at = planes + r * ccols;
        size_t width = col0 + ccols <= cols ? ccols : cols - col0;
        if (size == 8) /* float64, the common case: a loop the compiler unrolls */
            for (size_t q = 0; q < width; q++, v += 8)
                for (size_t j = 0; j < 8; j++)
                    at[j * count + q] = v[j];
        else
            for (size_t q = 0; q < width; q++, v += size)
                for (size_t j = 0; j < size; j++)
                    at[j * count + q] = v[j];
    }
    int rc = deflate_planes(planes, count, size, b->level, b->out[i], &len);
    free(planes);
    if (rc != Z_OK) {
        snprintf(err, errlen, "deflate failed (zlib error %d)", rc);
        return 1;
    }
    uint32_t sum = fletcher32(b->out[i], len);
    for (int k = 0; k < 4; k++)
        b->out[i][len + (size_t)k] = (unsigned char)(sum >> (8 * k));
    b->bytes[i] = len + 4;
    return 0;
}

/* Index i of a batch's loop (an mq_parallel_for body): the digest of the
 * dataset's values when the batch makes it (index 0), else a chunk. */
static int batch_item(void *ctx, int i, char *err, size_t errlen)
{
    chunk_batch *b = ctx;
    int rc = 0;
    if (!b->digesting || i > 0)
        rc = filter_chunk(ctx, i - b->digesting, err, errlen);
    else
        b->digest = mq_digest(b->digest, b->data,
                              (size_t)b->dims[0] * (size_t)b->dims[1] * b->size);
    b->done[i] = rc == 0;
    return rc;
}

/* The n items of b's loop on every core; those an interrupt (Ctrl-C) left
 * undone then on this thread, so that a study is saved whole even then
 * (an ensemble's checkpoint on Ctrl-C); 0, or -1 with the reason in err. */
static int run_batch(chunk_batch *b, int n, char *err, size_t errlen)
{
    memset(b->done, 0, sizeof b->done);
    int rc = mq_parallel_for(n, batch_item, b, err, errlen);
    if (rc == 0 || !mq_parallel_interrupted())
        return rc;
    for (int i = 0; i < n; i++)
        if (!b->done[i] && batch_item(b, i, err, errlen) != 0)
            return -1;
    return 0;
}

int h5_write_deflated(hid_t set, int rank, const hsize_t *dims, const hsize_t chunk[2],
                      size_t size, int level, const void *data, uint64_t *digest, char *err,
                      size_t errlen)
{
    chunk_batch b = { .data = data, .rank = rank, .level = level, .size = size,
                      .digesting = digest != NULL, .digest = digest ? *digest : 0 };
    b.dims[0] = dims[0];
    b.dims[1] = rank > 1 ? dims[1] : 1;
    b.chunk[0] = chunk[0];
    b.chunk[1] = chunk[1];
    b.per_row = (b.dims[1] + chunk[1] - 1) / chunk[1];
    size_t chunks = (size_t)((b.dims[0] + chunk[0] - 1) / chunk[0] * b.per_row);
    int rc = 0;
    for (; rc == 0 && b.first < chunks; b.first += CHUNK_BATCH) {
        int n = (int)(chunks - b.first < CHUNK_BATCH ? chunks - b.first : CHUNK_BATCH);
        memset(b.out, 0, sizeof b.out);
        rc = run_batch(&b, n + b.digesting, err, errlen);
        if (b.digesting && rc == 0)
            *digest = b.digest;
        b.digesting = 0;
        for (int i = 0; rc == 0 && i < n; i++)
            if (H5Dwrite_chunk(set, H5P_DEFAULT, 0, b.offset[i], b.bytes[i], b.out[i]) < 0) {
                snprintf(err, errlen, "could not be written (out of memory?)");
                rc = -1;
            }
        for (int i = 0; i < n; i++)
            free(b.out[i]);
    }
    return rc;
}

