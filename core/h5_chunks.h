/* h5_chunks.h - a written dataset's chunks: their shape, and their
 * values filtered on every core (core-private, h5_checked.c's). */
#ifndef MQ_H5_CHUNKS_H
#define MQ_H5_CHUNKS_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

/* The chunk shape of a dataset of rank dims, elements of size bytes: at
 * most 1 MiB. A matrix is cut into about as many pieces along its rows as
 * along its columns (k x k chunks, k the square root of its size in MiB),
 * so that reading one column (an output over every sample) and reading one
 * row (a sample over every output) each decode about k chunks, but no
 * narrower than 64 columns (a narrow matrix, an expansion's degrees, in
 * whole rows): a chunk's rows are runs of memory; a vector is cut along
 * its length. Each dimension is then cut
 * evenly, so that the chunks at its end, which HDF5 stores whole, are
 * nearly full. */
void h5_chunk_shape(int rank, const hsize_t *dims, size_t size, hsize_t chunk[2]);

/* The values of set (rank, dims, chunk shape, elements of size bytes)
 * written chunk by chunk, 64 of them filtered at once on every
 * core, each written as it is stored (H5Dwrite_chunk, every filter
 * applied: mask 0), and, with digest, the digest of its values made
 * beside the first batch, from *digest (its name's) into it; 0, or -1
 * with the reason in err. */
int h5_write_deflated(hid_t set, int rank, const hsize_t *dims, const hsize_t chunk[2],
                      size_t size, int level, const void *data, uint64_t *digest, char *err,
                      size_t errlen);

#endif
