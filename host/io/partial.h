/* The partial-result format (.tlp): the exact statistics of a run or of a part of one (a
 * tile, a sample range, a checkpoint), with everything that defines the run, so that parts
 * can be checked against each other and merged, and a run resumed, to the same bytes.
 *
 * A documented little-endian binary (README "Partial results"; python/tracklab/_partial.py
 * reads it with numpy):
 *   8 bytes   magic "\x89TLP\r\n\x1a\n"
 *   u32       format version: 1 for a plane run, 2 for an image run (a view of a volume),
 *             whose file adds its medium: the header's image fields and the rays section
 *   u32       H, the length of the JSON header
 *   H bytes   the header: one JSON object (run definition, block shape, snapshots,
 *             provenance; sample_end is what the part holds, sample_target and
 *             snapshot_plan where its run goes), then zeros to a multiple of 8
 *   then, for the configurations in header order (count of them):
 *     count x (u32 plane index, u32 flags: bit 0 double precision)
 *     knot_count x (f64 z, f64 g)                   the profile's table (tables only)
 *     count x slot_count records                    the blocks, configuration-major
 *     count records                                 the tail (where has_tail)
 *     snapshot_count x count records                the snapshots
 *   version 2: the rays the configurations see (ray_values f64 in all after the table):
 *     count x (u32 K knots, u32 S segments)
 *     count x (K x f64 z, K x f64 g, and where S > 0: S + 1 x f64 boundaries, S x f64
 *              majorants, S x f64 controls)
 *   u32       CRC-32 (zlib's) of every byte before it
 * A record is record_bytes (the header's) long: u64 count, lookups, nonfinite, truncated; f64
 * mean, m2, m3, m4; and where the run's rays have majorant segments (80 bytes, where the
 * header says so; 64 otherwise) u64 crossings and the sum of their squares, sample by sample. */
#ifndef TL_IO_PARTIAL_H
#define TL_IO_PARTIAL_H

#include "core/run.h"
#include "core/run_state.h"
#include "io/json.h"

#include <stddef.h>

#define PARTIAL_VERSION_PLANE 1
#define PARTIAL_VERSION_IMAGE 2
#define PARTIAL_MAX_CONFIGURATIONS (16384.0 * 16384.0) /* the largest --size */
#define PARTIAL_MAX_KNOTS 16777216.0                   /* 2^24 knots: 256 MiB of table */
#define PARTIAL_MAX_RAY_VALUES 17179869184.0           /* 2^34 doubles: 128 GiB of rays */

struct partial {
    struct json_object header;
    int count;
    uint32_t *index, *flags;
    int knot_count;
    double *knot_z, *knot_g;
    uint64_t sample_target;  /* the end of the run's samples it belongs to: where a resume goes */
    int snapshot_plan_count; /* the snapshots its run takes, taken or not */
    uint64_t snapshot_plan[JSON_MAX_ARRAY];
    struct run_state state; /* blocks, tail and snapshots; count = the part's configurations */
    /* An image run's rays, as read (partial_run_definition checks and builds them): per
     * configuration its knot and segment counts, and ray_values doubles in the file's order. */
    int image;
    int crossings; /* its records hold the crossings (record_bytes 80) */
    uint32_t *ray_knots, *ray_segments;
    double *ray_values;
};

/* Writes the run's state (and metadata, for provenance) to path exactly. Returns 0, or -1
 * with errno set (a full disk). */
int partial_write(const char *path, const struct run_definition *run, const struct run_setup *setup,
                  const struct run_state *state, const struct metadata *metadata);

/* Reads and checks a partial file: magic, version, length, checksum. Returns 0, or -1 with a
 * one-line message naming the file and the fault. */
int partial_read(const char *path, struct partial *out, char *error, size_t error_size);
void partial_free(struct partial *p);

/* The run a partial result belongs to, rebuilt from its header (profile from its knots or
 * built-in name; an image run's rays of its tile, in a plane's array, from its rays section:
 * the other pixels' rays are left empty); usage errors for a header this version cannot use.
 * Free with partial_run_free. */
void partial_run_definition(const struct partial *p, const char *path, struct run_definition *run);
void partial_run_free(struct run_definition *run);

/* For a merge: moves the rays of a part's run (partial_run_definition of the part at path)
 * into the run's; a usage error where a pixel's ray is there already and differs. */
void partial_take_rays(struct run_definition *run, struct run_definition *part, const char *path);

/* For a run whose every ray is there (a merge or a part of the whole image): a usage error
 * unless they make the recorded medium (digest, empty rays, the densest ray the profile). */
void partial_check_image(const struct run_definition *run, const char *what);

/* Why the partial result does not belong to the run (NULL if it does): every field that
 * defines the numbers, except the sample counts and the tile, which the caller checks. */
const char *partial_mismatch(const struct partial *p, const struct run_definition *run);

#endif
