#define _POSIX_C_SOURCE 200809L
#include "cl/program_cache.h"

#include "core/places.h"
#include "core/fnv.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The file: this magic, the key's second digest, the binary's size and digest, the binary.
 * The binary's digest is checked before the driver sees it: PoCL takes a damaged binary
 * without a word, and may crash on it. */
static const char MAGIC[8] = "TLPROG2\n";
struct header {
    char magic[8];
    uint64_t check;
    uint64_t size;
    uint64_t digest;
};

/* The key's digest from offset: the source and everything a binary depends on. */
static uint64_t key_digest(uint64_t offset, const struct cl_target *t, const char *source,
                           const char *options)
{
    /* the source, its options and the device's identity; a NUL ends each part */
    const char *parts[] = {
        "tracklab program cache 1", source,     options,          t->name, t->platform_name,
        t->platform_version,        t->version, t->driver_version};
    uint64_t h = offset;
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++)
        h = fnv1a(h, parts[i], strlen(parts[i]) + 1);
    return h;
}

/* The file's path into path, and the check its header must hold; -1 where nothing is kept. */
static int cache_path(char *path, size_t size, uint64_t *check, const struct cl_target *t,
                      const char *source, const char *options)
{
    char dir[PATH_MAX];
    const char *chosen = getenv("TRACKLAB_PROGRAM_CACHE");
    if (chosen) {
        if (!chosen[0] || snprintf(dir, sizeof dir, "%s", chosen) >= (int)sizeof dir)
            return -1;
    } else {
        char base[PATH_MAX - 16];
        if (cache_directory(base, sizeof base) != 0)
            return -1;
        snprintf(dir, sizeof dir, "%s/programs", base);
    }
    /* a second offset: two independent 64-bit digests of the same key */
    *check = key_digest(FNV1A_OFFSET ^ UINT64_C(0x9e3779b97f4a7c15), t, source, options);
    int n = snprintf(path, size, "%s/%016llx.clbin", dir,
                     (unsigned long long)key_digest(FNV1A_OFFSET, t, source, options));
    return n < 0 || (size_t)n >= size ? -1 : 0;
}

/* The binary in the file at path if its header matches check, else NULL. */
static unsigned char *read_binary(const char *path, uint64_t check, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    struct header h;
    unsigned char *binary = NULL;
    if (fread(&h, sizeof h, 1, f) == 1 && memcmp(h.magic, MAGIC, sizeof MAGIC) == 0 &&
        h.check == check && h.size > 0 && h.size < ((uint64_t)1 << 32) &&
        (binary = malloc((size_t)h.size)) && fread(binary, 1, (size_t)h.size, f) == h.size &&
        fgetc(f) == EOF && fnv1a(FNV1A_OFFSET, binary, (size_t)h.size) == h.digest) {
        *size = (size_t)h.size;
    } else {
        free(binary);
        binary = NULL;
        unlink(path); /* stale or damaged: built again and kept anew */
    }
    fclose(f);
    return binary;
}

cl_program program_cache_load(cl_context context, const struct cl_target *target,
                              const char *source, const char *options)
{
    char path[PATH_MAX];
    uint64_t check;
    size_t size = 0;
    unsigned char *binary;
    if (cache_path(path, sizeof path, &check, target, source, options) != 0 ||
        !(binary = read_binary(path, check, &size)))
        return NULL;
    const unsigned char *binaries[] = {binary};
    cl_int loaded = CL_INVALID_BINARY, status;
    cl_program program =
        clCreateProgramWithBinary(context, 1, &target->device, &size, binaries, &loaded, &status);
    free(binary);
    if (status == CL_SUCCESS && loaded == CL_SUCCESS &&
        clBuildProgram(program, 1, &target->device, options, NULL, NULL) == CL_SUCCESS)
        return program;
    if (status == CL_SUCCESS)
        clReleaseProgram(program);
    unlink(path); /* the driver refused it: built from source and kept anew */
    return NULL;
}

/* Writes header and binary to a file of its own beside path, renamed into place. */
static void write_binary(const char *path, uint64_t check, const unsigned char *binary, size_t size)
{
    char dir[PATH_MAX], temporary[PATH_MAX + 32];
    snprintf(dir, sizeof dir, "%s", path);
    *strrchr(dir, '/') = '\0';
    if (make_directories(dir) != 0)
        return;
    snprintf(temporary, sizeof temporary, "%s.%ld.tmp", path, (long)getpid());
    FILE *f = fopen(temporary, "wb");
    if (!f)
        return;
    struct header h = {.check = check, .size = size, .digest = fnv1a(FNV1A_OFFSET, binary, size)};
    memcpy(h.magic, MAGIC, sizeof MAGIC);
    int written = fwrite(&h, sizeof h, 1, f) == 1 && fwrite(binary, 1, size, f) == size;
    if (fclose(f) != 0 || !written || rename(temporary, path) != 0)
        unlink(temporary);
}

void program_cache_store(cl_program program, const struct cl_target *target, const char *source,
                         const char *options)
{
    char path[PATH_MAX];
    uint64_t check;
    size_t size = 0;
    if (cache_path(path, sizeof path, &check, target, source, options) != 0 ||
        clGetProgramInfo(program, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, NULL) !=
            CL_SUCCESS ||
        size == 0)
        return;
    unsigned char *binary = malloc(size);
    unsigned char *binaries[] = {binary};
    if (binary && clGetProgramInfo(program, CL_PROGRAM_BINARIES, sizeof binaries, binaries, NULL) ==
                      CL_SUCCESS)
        write_binary(path, check, binary, size);
    free(binary);
}
