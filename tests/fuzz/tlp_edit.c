#include "tlp_edit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

static const unsigned char MAGIC[8] = {0x89, 'T', 'L', 'P', '\r', '\n', 0x1a, '\n'};

static uint64_t get(const unsigned char *p, int size)
{
    uint64_t v = 0;
    for (int i = 0; i < size; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

static void put(unsigned char *p, uint64_t v, int size)
{
    for (int i = 0; i < size; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

int tlp_parse(struct tlp *t, const unsigned char *data, size_t length)
{
    memset(t, 0, sizeof *t);
    if (length < 24 || memcmp(data, MAGIC, 8) != 0)
        return -1;
    t->version = (uint32_t)get(data + 8, 4);
    size_t header_length = get(data + 12, 4);
    size_t body = (16 + header_length + 7) / 8 * 8;
    if (body > length - 4)
        return -1;
    t->header = malloc(header_length + 1);
    t->body_length = length - 4 - body;
    t->body = malloc(t->body_length + 1);
    if (!t->header || !t->body)
        return -1;
    memcpy(t->header, data + 16, header_length);
    t->header[header_length] = '\0';
    memcpy(t->body, data + body, t->body_length);
    return 0;
}

int tlp_load(struct tlp *t, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    unsigned char *data = NULL;
    size_t length = 0, capacity = 0, got;
    do {
        if (length == capacity) {
            capacity = capacity ? 2 * capacity : 1 << 16;
            unsigned char *more = realloc(data, capacity);
            if (!more)
                break;
            data = more;
        }
        got = fread(data + length, 1, capacity - length, f);
        length += got;
    } while (got > 0);
    fclose(f);
    int status = data ? tlp_parse(t, data, length) : -1;
    free(data);
    return status;
}

unsigned char *tlp_bytes(const struct tlp *t, size_t *length)
{
    size_t header_length = strlen(t->header);
    size_t body = (16 + header_length + 7) / 8 * 8;
    *length = body + t->body_length + 4;
    unsigned char *data = calloc(*length, 1);
    if (!data)
        return NULL;
    memcpy(data, MAGIC, 8);
    put(data + 8, t->version, 4);
    put(data + 12, header_length, 4);
    memcpy(data + 16, t->header, header_length);
    memcpy(data + body, t->body, t->body_length);
    put(data + *length - 4, crc32(0L, data, (uInt)(*length - 4)), 4);
    return data;
}

int tlp_save(const struct tlp *t, const char *path)
{
    size_t length;
    unsigned char *data = tlp_bytes(t, &length);
    FILE *f = data ? fopen(path, "wb") : NULL;
    int status = f && fwrite(data, 1, length, f) == length ? 0 : -1;
    if (f && fclose(f) != 0)
        status = -1;
    free(data);
    return status;
}

void tlp_free(struct tlp *t)
{
    free(t->header);
    free(t->body);
    memset(t, 0, sizeof *t);
}

/* The value of "key": its start and length in the header (a flat object: strings without
 * escaped quotes, numbers, booleans, null, arrays of numbers). */
static const char *member(const struct tlp *t, const char *key, size_t *length)
{
    char quoted[96];
    snprintf(quoted, sizeof quoted, "\"%s\":", key);
    const char *at = strstr(t->header, quoted);
    if (!at)
        return NULL;
    at += strlen(quoted);
    while (*at == ' ')
        at++;
    const char *end = at;
    if (*end == '"')
        end = strchr(end + 1, '"') ? strchr(end + 1, '"') + 1 : end + strlen(end);
    else if (*end == '[')
        end = strchr(end, ']') ? strchr(end, ']') + 1 : end + strlen(end);
    else
        end += strcspn(end, ",}\n");
    *length = (size_t)(end - at);
    return at;
}

int tlp_set_member(struct tlp *t, const char *key, const char *value)
{
    size_t length, old = strlen(t->header);
    const char *at = member(t, key, &length);
    char *header;
    if (at) {
        size_t before = (size_t)(at - t->header);
        header = malloc(old - length + strlen(value) + 1);
        if (!header)
            return -1;
        memcpy(header, t->header, before);
        strcpy(header + before, value);
        strcat(header, at + length);
    } else {
        char *close = strrchr(t->header, '}');
        if (!close)
            return -1;
        size_t before = (size_t)(close - t->header);
        header = malloc(old + strlen(key) + strlen(value) + 8);
        if (!header)
            return -1;
        memcpy(header, t->header, before);
        sprintf(header + before, ",\"%s\":%s%s", key, value, close);
    }
    free(t->header);
    t->header = header;
    return 0;
}

double tlp_number(const struct tlp *t, const char *key)
{
    size_t length;
    const char *at = member(t, key, &length);
    if (!at)
        return NAN;
    if (strncmp(at, "true", 4) == 0)
        return 1.0;
    if (strncmp(at, "false", 5) == 0)
        return 0.0;
    return strtod(at, NULL);
}

/* The layout fields, clamped to what the body can hold so that offsets stay meaningful. */
static size_t field(const struct tlp *t, const char *key)
{
    double v = tlp_number(t, key);
    return v >= 0.0 && v < 1e9 ? (size_t)v : 0;
}

size_t tlp_index_at(const struct tlp *t, int configuration)
{
    (void)t; /* the table comes first */
    return (size_t)configuration * 8;
}

/* A record's bytes: the header's record_bytes (64 in older files, 80 with crossings). */
static size_t record(const struct tlp *t)
{
    double bytes = tlp_number(t, "record_bytes");
    return bytes == 80.0 ? 80 : 64;
}

static size_t records_at(const struct tlp *t)
{
    return field(t, "count") * 8 + field(t, "knot_count") * 16;
}

size_t tlp_record_bytes(const struct tlp *t)
{
    return record(t);
}

size_t tlp_record_count(const struct tlp *t)
{
    size_t rays = t->version == 2 ? (field(t, "count") + field(t, "ray_values")) * 8 : 0;
    size_t start = records_at(t), end = t->body_length > rays ? t->body_length - rays : 0;
    return end > start ? (end - start) / record(t) : 0;
}

size_t tlp_block_at(const struct tlp *t, int configuration, int slot, enum tlp_field f)
{
    return records_at(t) +
           ((size_t)configuration * field(t, "slot_count") + (size_t)slot) * record(t) +
           (size_t)f * 8;
}

size_t tlp_tail_at(const struct tlp *t, int configuration, enum tlp_field f)
{
    return records_at(t) + field(t, "count") * field(t, "slot_count") * record(t) +
           (size_t)configuration * record(t) + (size_t)f * 8;
}

size_t tlp_snapshot_at(const struct tlp *t, int snapshot, int configuration, enum tlp_field f)
{
    size_t count = field(t, "count");
    size_t tail = field(t, "has_tail") ? count : 0;
    return records_at(t) + (count * field(t, "slot_count") + tail) * record(t) +
           ((size_t)snapshot * count + (size_t)configuration) * record(t) + (size_t)f * 8;
}

size_t tlp_ray_counts_at(const struct tlp *t, int configuration)
{
    size_t section = (field(t, "count") + field(t, "ray_values")) * 8;
    size_t start = section <= t->body_length ? t->body_length - section : 0;
    return start + (size_t)configuration * 8;
}

uint32_t tlp_get_u32(const struct tlp *t, size_t at)
{
    return at + 4 <= t->body_length ? (uint32_t)get(t->body + at, 4) : 0;
}

size_t tlp_ray_at(const struct tlp *t, int configuration, uint32_t *knots, uint32_t *segments)
{
    size_t at = tlp_ray_counts_at(t, (int)field(t, "count"));
    for (int c = 0; c <= configuration; c++) {
        *knots = tlp_get_u32(t, tlp_ray_counts_at(t, c));
        *segments = tlp_get_u32(t, tlp_ray_counts_at(t, c) + 4);
        if (c < configuration)
            at += (2 * (size_t)*knots + (*segments ? 3 * (size_t)*segments + 1 : 0)) * 8;
    }
    return at;
}

void tlp_put_u32(struct tlp *t, size_t at, uint32_t v)
{
    if (at + 4 <= t->body_length)
        put(t->body + at, v, 4);
}

void tlp_put_u64(struct tlp *t, size_t at, uint64_t v)
{
    if (at + 8 <= t->body_length)
        put(t->body + at, v, 8);
}

void tlp_put_f64(struct tlp *t, size_t at, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    tlp_put_u64(t, at, bits);
}

void tlp_insert(struct tlp *t, size_t at, size_t n)
{
    if (at > t->body_length)
        at = t->body_length;
    unsigned char *body = realloc(t->body, t->body_length + n + 1);
    if (!body)
        return;
    memmove(body + at + n, body + at, t->body_length - at);
    memset(body + at, 0, n);
    t->body = body;
    t->body_length += n;
}

void tlp_remove(struct tlp *t, size_t at, size_t n)
{
    if (at >= t->body_length)
        return;
    if (n > t->body_length - at)
        n = t->body_length - at;
    memmove(t->body + at, t->body + at + n, t->body_length - at - n);
    t->body_length -= n;
}
