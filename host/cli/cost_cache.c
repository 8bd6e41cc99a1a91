#include "cli/cost_cache.h"

#include "core/places.h"
#include "io/output_files.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_ENTRIES = 512, KEY_SIZE = 800, NAME_SIZE = 64, MAX_TERMS = 4, MAX_FIELDS = 8 };
static const char UNMEASURED[] = "-"; /* a term not measured (an estimator off segments) */
static const char *const MEDIUM_NAMES[] = {"profile", "volume", "volume-grid"};

struct entry {
    char device[KEY_SIZE], estimator[NAME_SIZE];
    enum cost_medium medium;
    struct cost_model model;
};

static struct entry entries[MAX_ENTRIES];
static int entry_count = -1; /* -1: not read yet */

static char path_text[4200], directory_text[4096];

const char *cost_cache_path(void)
{
    if (cache_directory(directory_text, sizeof directory_text) != 0)
        return NULL;
    snprintf(path_text, sizeof path_text, "%s/cost-models.tsv", directory_text);
    return path_text;
}

const char *cost_cache_device_key(const struct cl_target *target)
{
    static char key[KEY_SIZE];
    snprintf(key, sizeof key, "%s | %s | %s", target->name, target->platform_name,
             target->driver_version);
    for (char *c = key; *c; c++)
        if (*c == '\t' || *c == '\n')
            *c = ' ';
    return key;
}

const char *cost_medium_name(enum cost_medium medium)
{
    return MEDIUM_NAMES[medium];
}

/* The medium kind a field names, or -1. */
static int medium_of(const char *field)
{
    for (int m = 0; m < (int)(sizeof MEDIUM_NAMES / sizeof MEDIUM_NAMES[0]); m++)
        if (strcmp(field, MEDIUM_NAMES[m]) == 0)
            return m;
    return -1;
}

/* The line's tab-separated fields, its newline cut; returns how many (MAX_FIELDS: too
 * many). */
static int split_fields(char *line, char *fields[MAX_FIELDS])
{
    line[strcspn(line, "\n")] = '\0';
    int count = 0;
    for (char *at = line; count < MAX_FIELDS; count++) {
        fields[count] = at;
        at = strchr(at, '\t');
        if (!at)
            return count + 1;
        *at++ = '\0';
    }
    return count;
}

/* A whole field as a number; "-" (only where unmeasured_ok) is NaN. 0 where it is neither. */
static int parse_term(const char *field, int unmeasured_ok, double *out)
{
    if (unmeasured_ok && strcmp(field, UNMEASURED) == 0) {
        *out = NAN;
        return 1;
    }
    char *end;
    *out = strtod(field, &end);
    return field[0] && !*end;
}

/* One line into *e: device, estimator, [medium,] per sample, per lookup[, per crossing[,
 * per placement]]; a line without the medium kind is an older build's, a profile's (four
 * or five fields). The walk's terms a line lacks are NaN. */
static int parse_entry(char *line, struct entry *e)
{
    char *field[MAX_FIELDS];
    int count = split_fields(line, field);
    if (count < 4 || strlen(field[0]) >= KEY_SIZE || strlen(field[1]) >= NAME_SIZE)
        return 0;
    int medium = medium_of(field[2]), first = medium >= 0 ? 3 : 2, terms = count - first;
    if (terms < 2 || terms > MAX_TERMS)
        return 0;
    double term[MAX_TERMS] = {NAN, NAN, NAN, NAN};
    for (int t = 0; t < terms; t++)
        if (!parse_term(field[first + t], t >= 2, &term[t]))
            return 0;
    struct cost_model *m = &e->model;
    *m = (struct cost_model){term[0], term[1], term[2], term[3]};
    if (!(m->per_sample >= 0.0) || !(m->per_lookup > 0.0) || m->per_crossing < 0.0 ||
        m->per_placement < 0.0)
        return 0;
    strcpy(e->device, field[0]);
    strcpy(e->estimator, field[1]);
    e->medium = medium >= 0 ? (enum cost_medium)medium : COST_PROFILE;
    return 1;
}

static void read_cache(void)
{
    if (entry_count >= 0)
        return;
    entry_count = 0;
    const char *path = cost_cache_path();
    FILE *f = path ? fopen(path, "r") : NULL;
    if (!f)
        return;
    char line[KEY_SIZE + 256];
    while (entry_count < MAX_ENTRIES && fgets(line, sizeof line, f))
        if (line[0] != '#' && parse_entry(line, &entries[entry_count]))
            entry_count++;
    fclose(f);
}

/* The entry of that key, or entry_count where there is none. */
static int entry_index(const char *device_key, const char *estimator, enum cost_medium medium)
{
    int i = 0;
    while (i < entry_count &&
           (strcmp(entries[i].device, device_key) != 0 ||
            strcmp(entries[i].estimator, estimator) != 0 || entries[i].medium != medium))
        i++;
    return i;
}

int cost_cache_find(const char *device_key, const char *estimator, enum cost_medium medium,
                    struct cost_model *out)
{
    read_cache();
    int i = entry_index(device_key, estimator, medium);
    if (i == entry_count)
        return 0;
    *out = entries[i].model;
    return 1;
}

/* A walk term's field: the number, or "-" where it was not measured. */
static void write_term(char out[32], double term)
{
    if (isnan(term))
        snprintf(out, 32, "%s", UNMEASURED);
    else
        snprintf(out, 32, "%.17g", term);
}

static int write_entries(const char *temp, void *data)
{
    (void)data;
    FILE *f = fopen(temp, "w");
    if (!f)
        return -1;
    fputs("# tracklab cost models (advise --recalibrate renews them): device\testimator\t"
          "medium\tseconds per sample\tseconds per lookup\tseconds per segment crossing\t"
          "seconds per segment placement\n",
          f);
    for (int i = 0; i < entry_count; i++) {
        const struct cost_model *m = &entries[i].model;
        char crossing[32], placement[32];
        write_term(crossing, m->per_crossing);
        write_term(placement, m->per_placement);
        fprintf(f, "%s\t%s\t%s\t%.17g\t%.17g\t%s\t%s\n", entries[i].device, entries[i].estimator,
                cost_medium_name(entries[i].medium), m->per_sample, m->per_lookup, crossing,
                placement);
    }
    return fclose(f) == 0 ? 0 : -1;
}

int cost_cache_store(const char *device_key, const char *estimator, enum cost_medium medium,
                     const struct cost_model *model)
{
    read_cache();
    int i = entry_index(device_key, estimator, medium);
    if (i == MAX_ENTRIES || strlen(device_key) >= KEY_SIZE || strlen(estimator) >= NAME_SIZE)
        return -1;
    if (i == entry_count)
        entry_count++;
    snprintf(entries[i].device, KEY_SIZE, "%s", device_key);
    snprintf(entries[i].estimator, NAME_SIZE, "%s", estimator);
    entries[i].medium = medium;
    entries[i].model = *model;
    const char *path = cost_cache_path();
    if (!path || make_directories(directory_text) != 0 ||
        output_replace_now(path, write_entries, NULL) != 0) {
        fprintf(stderr,
                "tracklab: warning: cannot keep the cost model in %s: %s; it will be "
                "measured again next time\n",
                path ? path : "a cache (set XDG_CACHE_HOME or HOME)", strerror(errno));
        return -1;
    }
    return 0;
}
