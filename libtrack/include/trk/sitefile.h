/**
 * @file trk/sitefile.h
 * @brief The compiled site file: write into and load from a caller buffer (zero-copy).
 *
 * Layout (docs/site-format.md): a 64-byte header (magic "TRKSITE\0", version, CRC-32 of
 * everything after the first 16 bytes, total size), a section table, then sections, each
 * starting at an 8-byte aligned offset. All integers and floats are little-endian IEEE-754;
 * records have the exact layout of the C structs on every supported ABI (x86-64, aarch64,
 * armhf, Cortex-M), so the loader points trk_site_t straight into the buffer.
 * The loading buffer must be 8-byte aligned (malloc() memory is) and must outlive the site.
 */
#ifndef TRK_SITEFILE_H
#define TRK_SITEFILE_H

#include <stddef.h>
#include <stdint.h>
#include "trk/status.h"
#include "trk/compile.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Format version written by this library; the loader accepts only this major version. The
 *  highest minor version it writes: 2 when a site has connectors or slab losses (files
 *  without them are written as minor 0, byte for byte as before; 1 marks learned files). */
#define TRK_SITEFILE_VERSION_MAJOR 1u
#define TRK_SITEFILE_VERSION_MINOR 2u
/** Size of the fixed header [bytes]. */
#define TRK_SITEFILE_HEADER_SIZE 64u

/**
 * @brief Bytes needed to write @p site.
 * @param site a compiled or loaded site with plan and aux (must not be NULL)
 * @param bytes receives the size
 * @return TRK_OK; TRK_E_ARG for NULL or a site without plan; TRK_E_RANGE if > 4 GiB
 */
trk_status_t trk_sitefile_size(const trk_site_t *site, size_t *bytes);

/**
 * @brief Serialise @p site into @p buf (no alignment requirement for writing).
 * @param site the site; @param buf destination; @param len its size
 * @param written if not NULL, receives the bytes written (= trk_sitefile_size())
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_NOMEM if len is short
 */
trk_status_t trk_sitefile_write(const trk_site_t *site, void *buf, size_t len, size_t *written);

/**
 * @brief Validate and map a compiled site file held in @p buf.
 * @param buf   file contents, 8-byte aligned; never written
 * @param len   bytes in buf (may exceed the file size)
 * @param store receives the site; pointers reference buf
 * @return TRK_OK;
 *         TRK_E_ARG for NULL or a misaligned buf;
 *         TRK_E_FORMAT for a wrong magic (not a site file), inconsistent sections, an
 *         index out of range or a name (room, floor, material, AP set) that fills its
 *         array without a terminating NUL;
 *         TRK_E_VERSION for another major version;
 *         TRK_E_NOMEM when len is shorter than the header or the size it announces
 *         (truncated file);
 *         TRK_E_CHECKSUM when the CRC-32 does not match;
 *         TRK_E_UNSUPPORTED on a big-endian host
 */
trk_status_t trk_sitefile_load(const void *buf, size_t len, trk_site_store_t *store);

/**
 * @brief CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320, init/xorout 0xFFFFFFFF).
 * @param crc previous value (0 to start); @param data bytes; @param n count
 */
uint32_t trk_crc32(uint32_t crc, const void *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif /* TRK_SITEFILE_H */
