/* codec.h — private to lib/store: one column of doubles to a blob and back, bit for bit. */
#ifndef SL_STORE_CODEC_H
#define SL_STORE_CODEC_H

#include <stddef.h>
#include <stdint.h>

/* Codecs (the first byte of every blob):
 *   SL__CODEC_RAW    little-endian IEEE doubles, 8 bytes each
 *   SL__CODEC_SHUF   raw doubles byte-shuffled (all first bytes, then all second bytes, …)
 *                    and deflated (zlib level 1): exponents and high mantissa bytes of a
 *                    smooth signal repeat, so their planes compress
 *   SL__CODEC_XSHUF  as SHUF after XOR with the previous value's bits, which zeroes the
 *                    bytes that consecutive samples share */
enum { SL__CODEC_RAW = 0, SL__CODEC_SHUF = 1, SL__CODEC_XSHUF = 2 };

/* Encodes n values x[0], x[stride], … with codec into a malloc()ed blob (*len bytes).
 * SL__CODEC_AUTO tries XSHUF and keeps it when it is below 7/8 of the raw size, else RAW.
 * 0 or SL_ENOMEM. */
#define SL__CODEC_AUTO (-1)
int sl__codec_encode(int codec, const double *x, size_t n, size_t stride, unsigned char **blob,
                     size_t *len);

/* Decodes a blob of n values into out[0], out[stride], …; SL_EIO when it is not n values. */
int sl__codec_decode(const unsigned char *blob, size_t len, size_t n, double *out,
                     size_t stride);

#endif
