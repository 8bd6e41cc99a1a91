/* Structure-aware edits of a partial result (.tlp, host/io/partial.h) for the crafted-file
 * tests and the partial fuzzer: a header member's value replaced, a field of the
 * configuration table or of a record overwritten; saving recomputes the header length, its
 * padding and the CRC, so that the reader's checks of every field are what gets tested, not
 * its checksum. */
#ifndef TL_TESTS_TLP_EDIT_H
#define TL_TESTS_TLP_EDIT_H

#include <stddef.h>
#include <stdint.h>

struct tlp {
    uint32_t version; /* the format's: 1 a plane run's, 2 an image run's */
    char *header;     /* the JSON text, NUL-terminated, without padding */
    unsigned char *body;
    size_t body_length;
};

/* From bytes (a well-formed file); 0, or -1 if they are not one. */
int tlp_parse(struct tlp *t, const unsigned char *data, size_t length);
int tlp_load(struct tlp *t, const char *path);
/* The file's bytes, with a fresh header length, padding and CRC. free() them. */
unsigned char *tlp_bytes(const struct tlp *t, size_t *length);
int tlp_save(const struct tlp *t, const char *path);
void tlp_free(struct tlp *t);

/* Replaces the value of header member key with the JSON text value (added if missing).
 * Returns 0, or -1 for a header without that layout. */
int tlp_set_member(struct tlp *t, const char *key, const char *value);
/* A header member's number (NaN when missing). */
double tlp_number(const struct tlp *t, const char *key);

/* Byte offsets in the body, from the header's layout fields. */
enum tlp_field {
    TLP_COUNT,
    TLP_LOOKUPS,
    TLP_NONFINITE,
    TLP_TRUNCATED,
    TLP_MEAN,
    TLP_M2,
    TLP_M3,
    TLP_M4,
    TLP_CROSSINGS, /* records of 80 bytes only */
    TLP_CROSSINGS_SQUARED
};
/* The records of the body: their count and size. */
size_t tlp_record_count(const struct tlp *t);
size_t tlp_record_bytes(const struct tlp *t);
size_t tlp_index_at(const struct tlp *t, int configuration); /* u32 index; flags at +4 */
size_t tlp_block_at(const struct tlp *t, int configuration, int slot, enum tlp_field field);
size_t tlp_tail_at(const struct tlp *t, int configuration, enum tlp_field field);
size_t tlp_snapshot_at(const struct tlp *t, int snapshot, int configuration, enum tlp_field field);
/* An image run's rays section (version 2), at the end of the body: configuration c's u32
 * knot count (its u32 segment count at +4), and the offset of its first value, *knots and
 * *segments its counts (the values: K z, K g, and where S > 0, S + 1 boundaries, S
 * majorants, S controls, each f64). */
size_t tlp_ray_counts_at(const struct tlp *t, int configuration);
size_t tlp_ray_at(const struct tlp *t, int configuration, uint32_t *knots, uint32_t *segments);
uint32_t tlp_get_u32(const struct tlp *t, size_t at);
/* Overwrites bytes of the body (out of range: nothing). */
void tlp_put_u32(struct tlp *t, size_t at, uint32_t v);
void tlp_put_u64(struct tlp *t, size_t at, uint64_t v);
void tlp_put_f64(struct tlp *t, size_t at, double v);
/* Inserts n zero bytes at body offset at; removes n bytes there. */
void tlp_insert(struct tlp *t, size_t at, size_t n);
void tlp_remove(struct tlp *t, size_t at, size_t n);

#endif
